#pragma once
// The volume table of a series: volumes.csv, volumes.json, the volumes.svg chart and the stdout table.

#include <volchange/filters/volume_interval.h>

#include <string>
#include <vector>

namespace volchange::cli {

struct IntervalVolume {
  std::string from, to;  ///< ISO dates
  long days = 0;
  double removed_m3 = 0.0, added_m3 = 0.0;
  double cumulative_removed_m3 = 0.0;  ///< removed from the first date up to `to`
  double removed_m3_per_day = 0.0;
  double leaf_size_m = 0.0;  ///< the detector's finest voxel edge for this interval
  /// The 95% intervals of removed_m3, added_m3 (the pair's) and cumulative_removed_m3 (VolumeInterval::sum
  /// of the pairs' up to `to`).
  VolumeInterval removed, added, cumulative_removed;
};

/// Columns exactly: from,to,days,removed_m3,added_m3,cumulative_removed_m3,removed_m3_per_day, then the
/// 95% intervals: removed_m3_lo95,removed_m3_hi95,added_m3_lo95,added_m3_hi95,cumulative_removed_m3_lo95,
/// cumulative_removed_m3_hi95.
void writeVolumesCsv(const std::string& path, const std::vector<IntervalVolume>& intervals);
/// {"intervals": [...same fields, and leaf_size_m, removed_m3_ci95 / added_m3_ci95 / cumulative_removed_m3_ci95
/// ([lo, hi]) and removed_m3_sigma / added_m3_sigma...], "totals": {removed_m3, added_m3, days,
/// removed_m3_per_day, removed_m3_ci95, added_m3_ci95},
/// "leaf_size_m": \p series_leaf_size_m (null when 0: each pair's leaf from its own --depth)}.
void writeVolumesJson(const std::string& path, const std::vector<IntervalVolume>& intervals,
                      double series_leaf_size_m);
/// Cumulative removed volume (left axis, line, its 95% interval shaded) and the daily removal rate per
/// interval (right axis, bars) against the dates, hand-written SVG.
void writeVolumesSvg(const std::string& path, const std::vector<IntervalVolume>& intervals);
/// The per-interval table as printed on stdout.
std::string volumesTable(const std::vector<IntervalVolume>& intervals);

}  // namespace volchange::cli
