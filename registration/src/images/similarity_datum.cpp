#include <volchange/registration/similarity_datum.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace volchange::registration {

Similarity estimateSimilarity(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  Similarity s;
  const int n = static_cast<int>(from.size());
  if (n < 3) return s;
  Eigen::Matrix3Xd A(3, n), B(3, n);
  for (int i = 0; i < n; ++i) {
    A.col(i) = from[i];
    B.col(i) = to[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(A, B, true);
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  s.scale = std::cbrt(sR.determinant());
  s.rotation = sR / s.scale;
  s.translation = T.topRightCorner<3, 1>();
  return s;
}

namespace {
bool nonCollinear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double area = (b - a).cross(c - a).norm();
  const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  return scale > 0.0 && area > 1e-3 * scale;
}
}  // namespace

RobustSimilarity estimateRobustSimilarity(const std::vector<Eigen::Vector3d>& from,
                                          const std::vector<Eigen::Vector3d>& to, double threshold_m) {
  RobustSimilarity best;
  const int n = static_cast<int>(from.size());
  best.inliers.assign(n, 0);
  if (n < 3) return best;
  auto consensus = [&](const Similarity& s, std::vector<char>* in, double* sum) {
    int count = 0;
    *sum = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = (s.apply(from[i]) - to[i]).norm();
      (*in)[i] = r <= threshold_m;
      if ((*in)[i]) {
        ++count;
        *sum += r * r;
      }
    }
    return count;
  };
  std::vector<std::array<int, 3>> samples;
  const long triples = static_cast<long>(n) * (n - 1) * (n - 2) / 6;
  if (triples <= 3000) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        for (int c = b + 1; c < n; ++c) samples.push_back({a, b, c});
  } else {
    std::mt19937 rng(20260101u);  // fixed seed: the datum of a block does not change from run to run
    std::uniform_int_distribution<int> pick(0, n - 1);
    while (samples.size() < 3000) {
      const int a = pick(rng), b = pick(rng), c = pick(rng);
      if (a != b && b != c && a != c) samples.push_back({a, b, c});
    }
  }
  double best_sum = 0.0;
  std::vector<char> in(n);
  for (const auto& t : samples) {
    if (!nonCollinear(to[t[0]], to[t[1]], to[t[2]]) || !nonCollinear(from[t[0]], from[t[1]], from[t[2]])) continue;
    const Similarity s = estimateSimilarity({from[t[0]], from[t[1]], from[t[2]]}, {to[t[0]], to[t[1]], to[t[2]]});
    double sum = 0.0;
    const int count = consensus(s, &in, &sum);
    if (count > best.inlier_count || (count == best.inlier_count && sum < best_sum)) {
      best.inlier_count = count;
      best_sum = sum;
      best.inliers = in;
      best.transform = s;
    }
  }
  if (best.inlier_count < 3) {
    // Collinear or nearly so (a single flight line): no 3-point sample defines a rotation about the line;
    // fall back to all points, which at least gives the scale and position.
    best.transform = estimateSimilarity(from, to);
    best.inliers.assign(n, 1);
    best.inlier_count = n;
  }
  for (int iteration = 0; iteration < 10; ++iteration) {
    std::vector<Eigen::Vector3d> f, t;
    for (int i = 0; i < n; ++i)
      if (best.inliers[i]) {
        f.push_back(from[i]);
        t.push_back(to[i]);
      }
    if (f.size() < 3) break;
    best.transform = estimateSimilarity(f, t);
    double sum = 0.0;
    const std::vector<char> previous = best.inliers;
    const int count = consensus(best.transform, &best.inliers, &sum);
    if (count < 3) {
      best.inliers = previous;
      break;
    }
    best.inlier_count = count;
    best.inlier_rmse = std::sqrt(sum / count);
    if (best.inliers == previous) break;
  }
  best.valid = best.inlier_count >= 3;
  return best;
}

double weakestRotationSigmaDegrees(const std::vector<Eigen::Vector3d>& positions, double sigma_m) {
  if (positions.size() < 2) return 180.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : positions) mean += p / static_cast<double>(positions.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : positions) scatter += (p - mean) * (p - mean).transpose();
  // A small rotation about axis e moves each position by the angle times its distance from e: the summed
  // squared distances are the information on the angle, least about the axis of the largest spread.
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const double lever2 = std::max(spread(0) + spread(1), 0.0);
  return lever2 > 0.0 ? std::min(180.0, sigma_m / std::sqrt(lever2) * 180.0 / M_PI) : 180.0;
}

void applySimilarity(const Similarity& s, ImageBlock* block) {
  for (auto& im : block->images) {
    if (!im.registered) continue;
    const Eigen::Matrix3d R = im.pose.rotation() * s.rotation.transpose();
    im.pose = CameraPose::fromRotationAndCentre(R, s.apply(im.pose.centre()));
  }
  for (auto& p : block->points)
    if (p.triangulated) p.position = s.apply(p.position);
}

}  // namespace volchange::registration
