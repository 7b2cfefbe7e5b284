#pragma once
// Generated surfaces with known geometry, and changed voxels made from the known change (not from the
// detector), so the volume stage is tested on its own.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/changed_voxel.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <map>
#include <random>

namespace volchange::test {

/// Samples surfaces like a photogrammetric cloud: uniform random positions at a mean spacing, Gaussian
/// noise along the surface normal. Every sample call can tag its points as changed.
class SiteSampler {
 public:
  SiteSampler(double spacing, double noise, std::uint32_t seed) : spacing_(spacing), noise_(noise), rng_(seed) {}

  /// Horizontal rectangle at height z; points where \p keep(x, y) is false are not sampled (occlusion, holes).
  void horizontal(PointCloud& cloud, Eigen::Vector2d min, Eigen::Vector2d max, double z, bool changed,
                  const std::function<bool(double, double)>& keep = {});
  /// Vertical rectangle from (x0,y0) to (x1,y1), z in [z0, z1].
  void wall(PointCloud& cloud, Eigen::Vector2d a, Eigen::Vector2d b, double z0, double z1, bool changed);
  /// The four walls and the roof of an axis-aligned box standing on z0.
  void box(PointCloud& cloud, Eigen::Vector2d min, Eigen::Vector2d max, double z0, double z1, bool changed);
  /// The mantle of a cone of base radius r and height h standing on z0.
  void cone(PointCloud& cloud, Eigen::Vector2d centre, double r, double h, double z0, bool changed);
  /// Isolated outliers uniformly in a box.
  void outliers(PointCloud& cloud, Eigen::Vector3d min, Eigen::Vector3d max, int count);

  /// Which points of each cloud were sampled as changed (parallel to cloud.points).
  std::vector<std::uint8_t>& changedOf(const PointCloud& cloud) { return changed_[&cloud]; }

 private:
  void add(PointCloud& cloud, const Eigen::Vector3d& p, const Eigen::Vector3d& normal, bool changed);
  double spacing_, noise_;
  std::mt19937 rng_;
  std::map<const PointCloud*, std::vector<std::uint8_t>> changed_;
};

/// Two dates of a generated site and the changed voxels the volume stage is fed.
struct SitePair {
  PointCloud reference, target;
  ChangedVoxels voxels;
};

/// VolumeFromChangedVoxels on \p pair with \p options.
VolumeFromChangedVoxels::Summary measureVolume(const SitePair& pair, const VolumeFromChangedVoxels::Options& options);

}  // namespace volchange::test
