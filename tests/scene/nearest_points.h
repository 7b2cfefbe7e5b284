#pragma once
// Distance to the nearest point of a cloud by a hash grid: an independent yardstick for the labels,
// sharing nothing with the generator's geometry.

#include <volchange/common/point_cloud.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace volchange::scene::test {

class NearestPoints {
 public:
  /// Global coordinates of \p cloud, bucketed in cubes of \p cell metres.
  NearestPoints(const PointCloud& cloud, double cell) : cell_(cell) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d p = cloud.global(i);
      points_.push_back(p);
      grid_[key(p)].push_back(static_cast<std::uint32_t>(i));
    }
  }

  /// Distance from \p p (global) to the nearest point, or infinity beyond one cell.
  double nearest(const Eigen::Vector3d& p) const {
    double best = std::numeric_limits<double>::infinity();
    const auto c = cellOf(p);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == grid_.end()) continue;
          for (const auto i : it->second) best = std::min(best, (points_[i] - p).norm());
        }
    return best <= cell_ ? best : std::numeric_limits<double>::infinity();
  }

 private:
  std::array<long, 3> cellOf(const Eigen::Vector3d& p) const {
    return {static_cast<long>(std::floor(p.x() / cell_)), static_cast<long>(std::floor(p.y() / cell_)),
            static_cast<long>(std::floor(p.z() / cell_))};
  }
  static std::uint64_t pack(long x, long y, long z) {
    return (static_cast<std::uint64_t>(x & 0x1fffff) << 42) | (static_cast<std::uint64_t>(y & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(z & 0x1fffff);
  }
  std::uint64_t key(const Eigen::Vector3d& p) const {
    const auto c = cellOf(p);
    return pack(c[0], c[1], c[2]);
  }

  double cell_;
  std::vector<Eigen::Vector3d> points_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
};

}  // namespace volchange::scene::test
