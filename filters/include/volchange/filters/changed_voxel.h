#pragma once
/// \file
/// A voxel the change detector found changed: what HierarchicalOctreeComparator hands to
/// VolumeFromChangedVoxels, to the CLI's changed-voxel PLY and to plugins.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace volchange {

/// An axis-aligned cube in the clouds' shared local frame (global = center + cloud shift).
struct ChangedVoxel {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double size = 0.0;      ///< edge length in metres
  double score = 0.0;     ///< the change score D of the density vectors (1/m^6)
  std::uint8_t depth = 0; ///< octree depth at which it was found changed
  /// -1: the reference had more there (removed), +1: the target had more (added).
  std::int8_t sign = 0;
};

using ChangedVoxels = std::vector<ChangedVoxel>;

}  // namespace volchange
