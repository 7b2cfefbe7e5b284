#include "clouds/changed_space.h"

#include <volchange/filters/hierarchical_octree_comparator.h>

#include <limits>

namespace volchange::registration::detail {

bool ChangedSpace::within(const Eigen::Vector3d& p, double radius) const {
  if (empty()) return false;
  float sq = 0.0f;
  return search_->nearest(p.cast<float>(), &sq) >= 0 && double(sq) <= radius * radius;
}

ChangedSpace ChangedSpace::detect(const std::vector<Eigen::Vector3f>& reference,
                                  const std::vector<Eigen::Vector3f>& target, double cell, double radius,
                                  int threads, const ProgressCallback& progress) {
  PointCloud ref, tgt;
  ref.points = reference;
  tgt.points = target;
  HierarchicalOctreeComparator comparator;
  HierarchicalOctreeComparator::Options options;
  options.leaf_size = cell;
  // Two coarse levels whatever the cell: the mask seeks the large changes the fit must leave out, and
  // one level at these coarse cells flags more of the stable space (the demolition series' first-to-last
  // crop, 5 m around both buildings, then no longer settles).
  options.max_coarse_subvoxel = std::numeric_limits<double>::infinity();
  // A swaying crown is no change for the volumes (PointRule::CrownCap), but no stable surface either: a
  // fit that keeps it slides (RepetitiveSiteAlignment.StartsFromAGivenInitialTransform and held-out site
  // 1041 refused as degenerate with the rule on), so the mask keeps the crowns it flags out of the fit.
  options.disabled_rules = static_cast<unsigned>(HierarchicalOctreeComparator::PointRule::CrownCap);
  options.threads = threads;
  options.progress = progress;
  comparator.setOptions(options);
  comparator.setReferenceCloud(ref);
  comparator.setTargetCloud(tgt);
  comparator.compute();

  ChangedSpace space;
  space.radius_ = radius;
  std::vector<Eigen::Vector3f> changed;
  auto collect = [&](const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& verdict,
                     std::size_t& count) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (verdict[i]) changed.push_back(points[i]), ++count;
  };
  collect(reference, comparator.referenceChanged(), space.changed_reference_);
  collect(target, comparator.targetChanged(), space.changed_target_);
  space.search_ = std::make_unique<PointSearch>(changed);
  return space;
}

}  // namespace volchange::registration::detail
