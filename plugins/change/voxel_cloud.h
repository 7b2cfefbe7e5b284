#pragma once
// Changed voxels as a cloud crossing the plugin boundary: centres as points, fields size, score, depth, sign.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/changed_voxel.h>

namespace volchange::plugins {

PointCloud voxelsToCloud(const ChangedVoxels& voxels, const Eigen::Vector3d& shift);

/// The inverse; each field may also carry CloudCompare's "scalar_" prefix (as in `volchange detect`'s
/// changed_voxels.ply). Centres are re-expressed in \p shift. Throws volchange::Error naming a missing field.
ChangedVoxels voxelsFromCloud(const PointCloud& cloud, const Eigen::Vector3d& shift);

}  // namespace volchange::plugins
