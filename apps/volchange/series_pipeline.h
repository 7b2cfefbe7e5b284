#pragma once
// The series computation that `volchange series` and `volchange run` share: detect on every consecutive pair of
// dates, every interval at one leaf, then the volume table, chart, combined change cloud and its renderings.

#include "detect_pair.h"
#include "series_manifest.h"
#include "series_report.h"

#include <string>
#include <vector>

namespace volchange::cli {

struct SeriesSettings {
  PairChangeOptions detect;
  std::string cloud_extension = "ply";  ///< of the per-point cloud outputs: ply, las or laz
  /// Align every date onto the first before detection (each georeferenced on its own).
  bool align = false;
  bool verbose = true;  ///< progress lines on stderr
  std::string command = "series";  ///< prefixes the progress lines and warnings
};

/// Runs the series of \p entries (at least two, dates increasing) and writes into \p outdir (created if needed):
/// one folder per pair (FROM_TO/, what `volchange detect` writes), volumes.csv, volumes.json, volumes.svg,
/// changes_by_date.<ext>, changes_top.png, changes_oblique.png, and alignment/ with --align. Everything is
/// computed in a staging folder inside \p outdir and moved into place only once all of it is written, so a
/// failure leaves what an earlier run wrote as it was and nothing half-written. Returns the intervals (their
/// table is what the caller prints).
std::vector<IntervalVolume> runSeriesPipeline(const std::vector<SurveyEntry>& entries, const SeriesSettings& settings,
                                              const std::string& outdir);

}  // namespace volchange::cli
