#pragma once
// The change between two dates as `volchange detect` computes it (comparator, then volumes on its finest
// changed voxels), with everything a plugin hands back; one place for the volchange detect plugin and
// qVolChange, so that the two give the same result.

#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <cstdint>
#include <vector>

namespace volchange::plugins {

struct PairChangeOptions {
  HierarchicalOctreeComparator::Options detection;
  VolumeFromChangedVoxels::Options volume;
};

struct PairChange {
  HierarchicalOctreeComparator::Summary detection;
  VolumeFromChangedVoxels::Summary volume;
  ChangedVoxels voxels;  ///< finest changed voxels, local frame of the clouds' shared shift
  std::vector<std::uint8_t> reference_changed, target_changed;
  std::vector<float> reference_scores, target_scores;
};

/// \p reference and \p target share one shift. Throws volchange::Error on invalid options or input.
PairChange comparePair(const PointCloud& reference, const PointCloud& target, const PairChangeOptions& options);

}  // namespace volchange::plugins
