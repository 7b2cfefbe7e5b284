#pragma once
// What `volchange detect` does with one pair of dates, shared with `volchange series` so that a series is
// exactly a sequence of detects: the options, the computation (volchange::comparePair) and the folder.

#include "command_line.h"

#include <volchange/common/point_cloud.h>
#include <volchange/filters/pair_change.h>

#include <chrono>
#include <string>

namespace volchange::cli {

/// detect's options (--depth, --coarse-depth, --leaf-size, --subvoxels, --threshold, --min-component,
/// --min-component-extent, --surface-distance, --plane-distance, --max-hole-size, --grid-size, --registration-residual, --threads,
/// --format); their defaults are the library's.
void addDetectOptions(po::options_description& options);
/// The extension --format gives the per-point cloud outputs: "ply" (the default), "las" or "laz".
std::string cloudOutputExtension(const po::variables_map& vm);
/// The options given on the command line, checked; progress on stderr unless --quiet.
PairChangeOptions detectOptionsFrom(const po::variables_map& vm);

/// Runs comparePair and, when \p outdir is not empty, writes there (created if needed) what detect writes:
/// reference.ply and target.ply (every input point in input order, all its fields, plus scalar_changed and
/// scalar_change_score), changed_voxels.ply, height_change.tif / .csv, changes.json and report.txt; the three
/// clouds with the extension \p cloud_extension (ply, las or laz) instead of .ply.
/// \p reference_path / \p target_path are only recorded in changes.json, whose "seconds" counts from
/// \p started (the caller's start, so that reading the clouds counts too).
PairChange detectPair(const PointCloud& reference, const PointCloud& target, const PairChangeOptions& options,
                      const std::string& outdir, const std::string& reference_path = {},
                      const std::string& target_path = {},
                      std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now(),
                      const std::string& cloud_extension = "ply");

}  // namespace volchange::cli
