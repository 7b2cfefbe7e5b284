#include <volchange/filters/changed_point_voxels.h>

#include <volchange/common/error.h>

#include <cmath>
#include <map>
#include <string>
#include <tuple>

namespace volchange {

ChangedVoxels voxelsOfChangedPoints(const PointCloud& reference, const std::vector<std::uint8_t>& reference_changed,
                                    const PointCloud& target, const std::vector<std::uint8_t>& target_changed,
                                    double leaf) {
  if (!(leaf > 0.0) || !std::isfinite(leaf)) throw Error("voxelsOfChangedPoints: leaf must be > 0 m");
  const auto check = [](const PointCloud& cloud, const std::vector<std::uint8_t>& flags, const char* which) {
    if (flags.size() != cloud.size())
      throw Error(std::string("voxelsOfChangedPoints: ") + which + " flags: " + std::to_string(flags.size()) +
                  " for " + std::to_string(cloud.size()) + " points");
  };
  check(reference, reference_changed, "reference");
  check(target, target_changed, "target");
  using Key = std::tuple<long long, long long, long long>;
  std::map<Key, std::pair<int, int>> counts;  // (reference, target) changed points
  const auto collect = [&](const PointCloud& cloud, const std::vector<std::uint8_t>& flags, bool is_target) {
    const Eigen::Vector3d delta = cloud.shift - reference.shift;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!flags[i]) continue;
      const Eigen::Vector3d k = ((cloud.points[i].cast<double>() + delta) / leaf).array().floor();
      auto& c = counts[{std::llround(k.x()), std::llround(k.y()), std::llround(k.z())}];
      (is_target ? c.second : c.first) += 1;
    }
  };
  collect(reference, reference_changed, false);
  collect(target, target_changed, true);
  ChangedVoxels voxels;
  voxels.reserve(counts.size());
  for (const auto& [k, c] : counts) {
    ChangedVoxel v;
    v.center = (Eigen::Vector3d(static_cast<double>(std::get<0>(k)), static_cast<double>(std::get<1>(k)),
                                static_cast<double>(std::get<2>(k))) +
                Eigen::Vector3d::Constant(0.5)) *
               leaf;
    v.size = leaf;
    v.score = std::abs(c.first - c.second);
    v.sign = c.first > c.second ? -1 : 1;
    voxels.push_back(v);
  }
  return voxels;
}

}  // namespace volchange
