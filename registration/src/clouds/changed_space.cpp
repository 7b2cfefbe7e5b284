#include "clouds/changed_space.h"

#include <volchange/filters/hierarchical_octree_comparator.h>

#include <cmath>

namespace volchange::registration::detail {

namespace {
constexpr std::int64_t kBias = 1 << 20;  // 21 bits per axis, signed cells around the local origin
}

std::uint64_t ChangedSpace::key(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d c = (p / cell_).array().floor();
  auto axis = [](double v) { return std::uint64_t(std::int64_t(v) + kBias) & ((1u << 21) - 1); };
  return (axis(c.x()) << 42) | (axis(c.y()) << 21) | axis(c.z());
}

bool ChangedSpace::contains(const Eigen::Vector3d& p) const {
  return !cells_.empty() && cells_.count(key(p)) > 0;
}

ChangedSpace ChangedSpace::detect(const std::vector<Eigen::Vector3f>& reference,
                                  const std::vector<Eigen::Vector3f>& target, double cell,
                                  const ProgressCallback& progress) {
  PointCloud ref, tgt;
  ref.points = reference;
  tgt.points = target;
  HierarchicalOctreeComparator comparator;
  HierarchicalOctreeComparator::Options options;
  options.leaf_size = cell;
  options.progress = progress;
  comparator.setOptions(options);
  comparator.setReferenceCloud(ref);
  comparator.setTargetCloud(tgt);
  comparator.compute();

  ChangedSpace space;
  space.cell_ = cell;
  auto mark = [&](const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& changed,
                  std::size_t& count) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!changed[i]) continue;
      ++count;
      const Eigen::Vector3d p = points[i].cast<double>();
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) space.cells_.insert(space.key(p + cell * Eigen::Vector3d(dx, dy, dz)));
    }
  };
  mark(reference, comparator.referenceChanged(), space.changed_reference_);
  mark(target, comparator.targetChanged(), space.changed_target_);
  return space;
}

}  // namespace volchange::registration::detail
