#pragma once
// The part of space the change detector found changed between the reference and the (currently
// aligned) target, as cells that the fine alignment keeps out of its fit.

#include <volchange/common/progress.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <unordered_set>
#include <vector>

namespace volchange::registration::detail {

class ChangedSpace {
 public:
  /// Runs the HierarchicalOctreeComparator on the two point sets (one local frame) with finest voxels
  /// of edge \p cell, then marks every cell holding a changed point of either date, grown by one cell
  /// so that the rim of a change (half-demolished walls, rubble edges) stays out too.
  static ChangedSpace detect(const std::vector<Eigen::Vector3f>& reference, const std::vector<Eigen::Vector3f>& target,
                             double cell, const ProgressCallback& progress);

  bool contains(const Eigen::Vector3d& p) const;
  bool empty() const { return cells_.empty(); }
  std::size_t changedReferencePoints() const { return changed_reference_; }
  std::size_t changedTargetPoints() const { return changed_target_; }
  double cell() const { return cell_; }

 private:
  std::uint64_t key(const Eigen::Vector3d& p) const;
  double cell_ = 1.0;
  std::unordered_set<std::uint64_t> cells_;
  std::size_t changed_reference_ = 0, changed_target_ = 0;
};

}  // namespace volchange::registration::detail
