#include <volchange/dense/synthetic_dense_accuracy.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace volchange::dense {

using registration::SyntheticCamera;
using registration::SyntheticScene;

double distanceToSurface(const SyntheticScene& scene, const Eigen::Vector3d& X) {
  const double h = scene.ground_half_size;
  const Eigen::Vector2d outside(std::max(0.0, std::abs(X.x()) - h), std::max(0.0, std::abs(X.y()) - h));
  double best = std::sqrt(X.z() * X.z() + outside.squaredNorm());
  for (const auto& box : scene.boxes) {
    const Eigen::Vector3d q = X.cwiseMax(box.min).cwiseMin(box.max);
    double d = (X - q).norm();
    if (d == 0.0) {  // inside: the nearest face
      d = std::numeric_limits<double>::infinity();
      for (int k = 0; k < 3; ++k) d = std::min({d, X[k] - box.min[k], box.max[k] - X[k]});
    }
    best = std::min(best, d);
  }
  return best;
}

std::vector<Eigen::Vector3d> visibleSurfaceSamples(const SyntheticScene& scene, const std::vector<SyntheticCamera>& cameras,
                                                   int stride, int min_views) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& cam : cameras) {
    const Eigen::Matrix3d Rt = cam.pose.rotation().transpose();
    const Eigen::Vector3d c = cam.pose.centre();
    for (int y = stride / 2; y < cam.intrinsics.height; y += stride)
      for (int x = stride / 2; x < cam.intrinsics.width; x += stride) {
        const Eigen::Vector2d n = cam.intrinsics.undistortToNormalized(Eigen::Vector2d(x, y));
        const Eigen::Vector3d d = Rt * Eigen::Vector3d(n.x(), n.y(), 1.0);
        double t, intensity;
        if (!scene.intersect(c, d, &t, &intensity)) continue;
        const Eigen::Vector3d X = c + t * d;
        int views = 0;
        for (const auto& other : cameras) {
          Eigen::Vector2d uv;
          if (!other.intrinsics.project(other.pose, X, &uv)) continue;
          if (uv.x() < 0 || uv.y() < 0 || uv.x() > other.intrinsics.width - 1 || uv.y() > other.intrinsics.height - 1) continue;
          const Eigen::Vector3d oc = other.pose.centre();
          const double dist = (X - oc).norm();
          double to;
          if (scene.intersect(oc, (X - oc) / dist, &to, &intensity) && to > dist * (1.0 - 1e-6) - 1e-6) ++views;
        }
        if (views >= min_views) out.push_back(X);
      }
  }
  return out;
}

DenseAccuracy measureDenseAccuracy(const PointCloud& cloud, const SyntheticScene& scene,
                                   const std::vector<Eigen::Vector3d>& truth_samples, double tolerance) {
  DenseAccuracy a;
  a.points = cloud.size();
  a.truth_samples = truth_samples.size();
  std::vector<double> d(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) d[i] = distanceToSurface(scene, cloud.global(i));
  if (!d.empty()) {
    std::sort(d.begin(), d.end());
    a.median_distance = d[d.size() / 2];
    a.p90_distance = d[std::min(d.size() - 1, d.size() * 9 / 10)];
  }
  // A hash grid of cells of the tolerance: a sample is covered when a point in its 27 cells is close.
  auto cellOf = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / tolerance)), static_cast<int>(std::floor(p.y() / tolerance)),
                           static_cast<int>(std::floor(p.z() / tolerance)));
  };
  auto keyOf = [](const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.x()) & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.y()) & 0x1FFFFF) << 21) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.z()) & 0x1FFFFF));
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < cloud.size(); ++i) grid[keyOf(cellOf(cloud.global(i)))].push_back(i);
  std::size_t covered = 0;
  for (const auto& X : truth_samples) {
    const Eigen::Vector3i c = cellOf(X);
    bool hit = false;
    for (int dz = -1; dz <= 1 && !hit; ++dz)
      for (int dy = -1; dy <= 1 && !hit; ++dy)
        for (int dx = -1; dx <= 1 && !hit; ++dx) {
          const auto it = grid.find(keyOf(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (std::size_t i : it->second)
            if ((cloud.global(i) - X).squaredNorm() <= tolerance * tolerance) {
              hit = true;
              break;
            }
        }
    covered += hit ? 1 : 0;
  }
  a.completeness = truth_samples.empty() ? 0.0 : static_cast<double>(covered) / truth_samples.size();
  return a;
}

}  // namespace volchange::dense
