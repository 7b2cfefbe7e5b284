#include <volchange/registration/feature_matching.h>

#include <opencv2/calib3d.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <limits>

namespace volchange::registration {

bool MatchingOptions::IsValid(std::string* error) const {
  if (!(ratio > 0.0 && ratio <= 1.0)) {
    *error = "ratio must be in (0, 1]";
    return false;
  }
  if (!(verification_threshold_px > 0.0)) {
    *error = "verification_threshold_px must be positive";
    return false;
  }
  if (kd_trees < 1 || kd_checks < 2) {
    *error = "kd_trees must be at least 1 and kd_checks at least 2";
    return false;
  }
  if (min_inliers < 8) {
    *error = "min_inliers must be at least 8 (a fundamental matrix needs 7 points)";
    return false;
  }
  return true;
}

namespace {

using DescriptorMatrix = Eigen::Matrix<float, Eigen::Dynamic, 128, Eigen::RowMajor>;

// Exhaustive search, both ways at once. Dot products of unit descriptors: larger is nearer, and
// ||a - b||^2 = 2 - 2 a.b.
struct BestTwo {
  float best = -2.0f, second = -2.0f;
  int index = -1;
  void offer(float dot, int i) {
    if (dot > best) {
      second = best;
      best = dot;
      index = i;
    } else if (dot > second) {
      second = dot;
    }
  }
  NearestTwo nearest() const {
    return {index, std::max(0.0f, 2.0f - 2.0f * best), std::max(0.0f, 2.0f - 2.0f * second)};
  }
};

void exactNearestTwo(const ImageFeatures& a, const ImageFeatures& b, std::vector<NearestTwo>* ab,
                     std::vector<NearestTwo>* ba) {
  const Eigen::Map<const DescriptorMatrix> A(a.descriptors.data(), static_cast<Eigen::Index>(a.size()), 128);
  const Eigen::Map<const DescriptorMatrix> B(b.descriptors.data(), static_cast<Eigen::Index>(b.size()), 128);
  std::vector<BestTwo> row(a.size()), col(b.size());
  // Blocks of rows keep the dot-product matrix small (1024 x |b| floats) whatever the feature counts.
  constexpr Eigen::Index kBlock = 1024;
  Eigen::MatrixXf dots;
  for (Eigen::Index r0 = 0; r0 < A.rows(); r0 += kBlock) {
    const Eigen::Index n = std::min(kBlock, A.rows() - r0);
    dots.noalias() = A.middleRows(r0, n) * B.transpose();
    for (Eigen::Index j = 0; j < dots.cols(); ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        const float d = dots(i, j);
        row[r0 + i].offer(d, static_cast<int>(j));
        col[j].offer(d, static_cast<int>(r0 + i));
      }
  }
  ab->resize(row.size());
  ba->resize(col.size());
  for (std::size_t i = 0; i < row.size(); ++i) (*ab)[i] = row[i].nearest();
  for (std::size_t j = 0; j < col.size(); ++j) (*ba)[j] = col[j].nearest();
}

FeatureMatches ratioAndMutual(const std::vector<NearestTwo>& ab, const std::vector<NearestTwo>& ba,
                              const MatchingOptions& options) {
  FeatureMatches out;
  // The ratio test is on distances, the neighbours give squared ones.
  const float ratio_sq = static_cast<float>(options.ratio * options.ratio);
  for (int i = 0; i < static_cast<int>(ab.size()); ++i) {
    const NearestTwo& n = ab[i];
    if (n.index < 0 || !(n.best_sq < ratio_sq * n.second_sq)) continue;
    if (options.mutual_check && ba[n.index].index != i) continue;
    out.emplace_back(i, n.index);
  }
  return out;
}

}  // namespace

FeatureMatches matchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const MatchingOptions& options) {
  if (a.size() < 2 || b.size() < 2) return {};
  if (options.matcher == DescriptorMatcher::Approximate)
    return matchDescriptors(a, DescriptorIndex(a, options.kd_trees), b, DescriptorIndex(b, options.kd_trees), options);
  std::vector<NearestTwo> ab, ba;
  exactNearestTwo(a, b, &ab, &ba);
  return ratioAndMutual(ab, ba, options);
}

FeatureMatches matchDescriptors(const ImageFeatures& a, const DescriptorIndex& index_a, const ImageFeatures& b,
                                const DescriptorIndex& index_b, const MatchingOptions& options) {
  if (a.size() < 2 || b.size() < 2) return {};
  const std::vector<NearestTwo> ab = index_b.nearestTwo(a, options.kd_checks);
  const std::vector<NearestTwo> ba = options.mutual_check ? index_a.nearestTwo(b, options.kd_checks) : std::vector<NearestTwo>();
  return ratioAndMutual(ab, ba, options);
}

FeatureMatches verifyMatches(const ImageFeatures& a, const ImageFeatures& b, const FeatureMatches& matches,
                             const MatchingOptions& options) {
  if (static_cast<int>(matches.size()) < options.min_inliers) return {};
  std::vector<cv::Point2f> pa, pb;
  pa.reserve(matches.size());
  pb.reserve(matches.size());
  for (const auto& [i, j] : matches) {
    pa.emplace_back(a.keypoints[i].x(), a.keypoints[i].y());
    pb.emplace_back(b.keypoints[j].x(), b.keypoints[j].y());
  }
  cv::Mat mask;
  // USAC seeds its own generator with a fixed state, so the same input gives the same inliers.
  const cv::Mat F = cv::findFundamentalMat(pa, pb, cv::USAC_MAGSAC, options.verification_threshold_px, 0.9999,
                                           10000, mask);
  if (F.empty() || mask.empty()) return {};
  FeatureMatches out;
  for (std::size_t k = 0; k < matches.size(); ++k)
    if (mask.at<unsigned char>(static_cast<int>(k))) out.push_back(matches[k]);
  if (static_cast<int>(out.size()) < options.min_inliers) return {};
  return out;
}

}  // namespace volchange::registration
