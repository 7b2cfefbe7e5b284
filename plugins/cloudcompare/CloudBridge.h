#pragma once
// Between CloudCompare's clouds and volchange's: one frame for both dates, the comparison, and the results
// back as scalar fields and a cloud of changed voxels. Shared by the menu action and the -VOLCHANGE command.

#include <volchange/filters/pair_change.h>

#include <QString>

class ccPointCloud;

namespace qvolchange {

/// What the dialog and the command line set; zeros mean "chosen from the data", as in `volchange detect`.
using Parameters = volchange::PairChangeOptions;

struct Outcome {
  volchange::HierarchicalOctreeComparator::Summary detection;
  volchange::VolumeFromChangedVoxels::Summary volume;
  std::size_t changed_voxels = 0;
  ccPointCloud* voxel_cloud = nullptr;  ///< new, owned by the caller: centres of the finest changed voxels
};

/// The cloud in volchange's form, in global coordinates re-expressed with \p shift. CloudCompare holds
/// each cloud with its own global shift and scale (local = (global + shift) * scale): two dates loaded with
/// -GLOBAL_SHIFT AUTO arrive in different frames, so both are brought back to global first.
volchange::PointCloud toVolchange(const ccPointCloud& cloud, const Eigen::Vector3d& shift);

/// The shift `volchange detect` would read \p reference with (its first point, rounded, for large
/// coordinates), so that both compare the same float coordinates.
Eigen::Vector3d sharedShift(const ccPointCloud& reference);

/// Compares \p reference with \p target, adds (or replaces) the scalar fields `changed` and `change_score`
/// on both, shows `change_score`, and builds the cloud of changed voxels in the reference's frame.
/// Throws volchange::Error (bad parameters, empty clouds, cancellation).
Outcome compareClouds(ccPointCloud& reference, ccPointCloud& target, const Parameters& parameters);

/// "[qVolChange] removed 12.3 m3, added 4.5 m3 (grid 0.40 m, 345 changed voxels)".
QString volumeLine(const Outcome& outcome);

}  // namespace qvolchange
