#pragma once
// The volume table of a series: volumes.csv, volumes.json, the volumes.svg chart and the stdout table.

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
};

/// Columns exactly: from,to,days,removed_m3,added_m3,cumulative_removed_m3,removed_m3_per_day.
void writeVolumesCsv(const std::string& path, const std::vector<IntervalVolume>& intervals);
/// {"intervals": [...same fields, and leaf_size_m...], "totals": {removed_m3, added_m3, days, removed_m3_per_day},
/// "leaf_size_m": \p series_leaf_size_m (null when 0: each pair's leaf from its own --depth)}.
void writeVolumesJson(const std::string& path, const std::vector<IntervalVolume>& intervals,
                      double series_leaf_size_m);
/// Cumulative removed volume (left axis, line) and the daily removal rate per interval (right axis,
/// bars) against the dates, hand-written SVG.
void writeVolumesSvg(const std::string& path, const std::vector<IntervalVolume>& intervals);
/// The per-interval table as printed on stdout.
std::string volumesTable(const std::vector<IntervalVolume>& intervals);

}  // namespace volchange::cli
