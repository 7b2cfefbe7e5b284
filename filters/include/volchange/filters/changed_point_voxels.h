#pragma once
/// \file
/// Voxels from per-point change labels: the voxels of a regular lattice that hold changed points of
/// either date. Feeds VolumeFromChangedVoxels from any labelling (another detector, a truth mask, a
/// manual selection in a viewer) at a resolution of the caller's choosing.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/changed_voxel.h>

#include <cstdint>
#include <vector>

namespace volchange {

/// The voxels of edge \p leaf (a lattice with a corner at the reference's local origin) holding points
/// flagged 1 in \p reference_changed or \p target_changed (one flag per point, in point order). The
/// target is taken in the reference's shift. Score: |reference - target| changed points in the voxel;
/// sign: -1 where the reference's outnumber the target's (removed), else +1. Lattice order, so the same
/// labels give the same voxels. Throws volchange::Error when a flag vector does not match its cloud or
/// \p leaf is not positive.
ChangedVoxels voxelsOfChangedPoints(const PointCloud& reference, const std::vector<std::uint8_t>& reference_changed,
                                    const PointCloud& target, const std::vector<std::uint8_t>& target_changed,
                                    double leaf);

}  // namespace volchange
