#pragma once
/// \file
/// Changed voxels as a cloud and back: centres as points, fields size, score, depth, sign. What
/// `volchange detect` writes as changed_voxels.ply and what crosses the plugin boundary.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/changed_voxel.h>

#include <string>

namespace volchange {

/// Centres held relative to \p shift; fields named \p field_prefix + size/score/depth/sign ("scalar_"
/// makes CloudCompare load them as scalar fields).
PointCloud changedVoxelsToCloud(const ChangedVoxels& voxels, const Eigen::Vector3d& shift,
                                const std::string& field_prefix = {});

/// The inverse; each field may carry CloudCompare's "scalar_" prefix or not. Centres are re-expressed in
/// \p shift. Throws volchange::Error naming a missing field or an invalid voxel.
ChangedVoxels changedVoxelsFromCloud(const PointCloud& cloud, const Eigen::Vector3d& shift);

}  // namespace volchange
