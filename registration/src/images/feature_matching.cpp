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
  if (min_inliers < 8) {
    *error = "min_inliers must be at least 8 (a fundamental matrix needs 7 points)";
    return false;
  }
  return true;
}

namespace {

using DescriptorMatrix = Eigen::Matrix<float, Eigen::Dynamic, 128, Eigen::RowMajor>;

struct BestTwo {
  float best = -2.0f, second = -2.0f;  // dot products: larger is nearer (unit descriptors)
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
  // ||a - b||^2 = 2 - 2 a.b for unit vectors; the ratio test is on distances.
  bool passesRatio(double ratio) const {
    const double d1 = std::sqrt(std::max(0.0, 2.0 - 2.0 * best));
    const double d2 = std::sqrt(std::max(0.0, 2.0 - 2.0 * second));
    return index >= 0 && d1 < ratio * d2;
  }
};

}  // namespace

FeatureMatches matchDescriptors(const ImageFeatures& a, const ImageFeatures& b, const MatchingOptions& options) {
  FeatureMatches out;
  if (a.size() < 2 || b.size() < 2) return out;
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
  for (int i = 0; i < static_cast<int>(row.size()); ++i) {
    if (!row[i].passesRatio(options.ratio)) continue;
    const int j = row[i].index;
    if (options.mutual_check && col[j].index != i) continue;
    out.emplace_back(i, j);
  }
  return out;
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
