#pragma once
// What `volchange detect` runs on one pair of dates, shared with `volchange series` so that a series is
// exactly a sequence of detects: change detection, volumes, and the pair's output folder.

#include "command_line.h"

#include <volchange/common/point_cloud.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::cli {

struct DetectOptions {
  HierarchicalOctreeComparator::Options comparator;
  VolumeFromChangedVoxels::Options volume;
};

/// detect's options (--depth, --coarse-depth, --leaf-size, --subvoxels, --threshold, --min-component,
/// --surface-distance, --grid-size, --threads), defaults from the data.
void addDetectOptions(po::options_description& options);
/// The options given on the command line, checked; progress on stderr unless --quiet.
DetectOptions detectOptionsFrom(const po::variables_map& vm);

struct DetectResult {
  HierarchicalOctreeComparator::Summary detection;
  VolumeFromChangedVoxels::Summary volume;
  ChangedVoxels voxels;                                   ///< finest changed voxels
  std::vector<std::uint8_t> reference_changed, target_changed;  ///< one per point
};

/// Detects the change from \p reference to \p target (same shift) and measures its volume. When
/// \p outdir is not empty, writes there (created if needed): removed.ply (changed reference points),
/// added.ply (changed target points), changed_voxels.csv, height_change.tif and .csv, summary.json and
/// report.txt (the full reports).
DetectResult detectPair(const PointCloud& reference, const PointCloud& target, const DetectOptions& options,
                        const std::string& outdir);

}  // namespace volchange::cli
