#pragma once
// The part of space the change detector found changed between the reference and the (currently
// aligned) target, as the space around its changed points that the fine alignment keeps out of its fit.

#include "clouds/point_search.h"

#include <volchange/common/progress.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace volchange::registration::detail {

class ChangedSpace {
 public:
  /// Runs the HierarchicalOctreeComparator on the two point sets (one local frame) with finest voxels
  /// of edge \p cell, and keeps its point-level verdicts: the space within \p radius of a changed point
  /// of either date is changed. On \p threads threads (0: all cores; the same whatever the number).
  static ChangedSpace detect(const std::vector<Eigen::Vector3f>& reference, const std::vector<Eigen::Vector3f>& target,
                             double cell, double radius, int threads, const ProgressCallback& progress);

  /// Thread-safe.
  bool contains(const Eigen::Vector3d& p) const { return within(p, radius_); }
  /// Within \p radius of a changed point (thread-safe): the changed space grown or shrunk.
  bool within(const Eigen::Vector3d& p, double radius) const;
  bool empty() const { return !search_ || search_->size() == 0; }
  std::size_t changedReferencePoints() const { return changed_reference_; }
  std::size_t changedTargetPoints() const { return changed_target_; }
  double radius() const { return radius_; }

 private:
  double radius_ = 0.0;
  std::unique_ptr<PointSearch> search_;  // over the changed points of both dates
  std::size_t changed_reference_ = 0, changed_target_ = 0;
};

}  // namespace volchange::registration::detail
