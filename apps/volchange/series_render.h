#pragma once
// changes_by_date.ply (every interval's change points, coloured by interval) and its PNG renderings.

#include <volchange/common/point_cloud.h>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::cli {

/// The colour of interval \p interval (1-based), as red, green, blue.
void intervalColour(int interval, std::uint8_t rgb[3]);

/// Appends the points of \p cloud flagged in \p changed to \p changes, with fields red, green, blue
/// (uchar, the interval's colour), scalar_change_interval (1-based) and scalar_change_sign (-1 removed:
/// a reference point, +1 added: a target point). \p changes takes the shift of the first cloud appended;
/// every later cloud must share it.
void appendChanges(PointCloud& changes, const PointCloud& cloud, const std::vector<std::uint8_t>& changed,
                   int interval, int sign);

/// Appends the points of \p more, built by appendChanges, to \p changes (same shift).
void appendChangePoints(PointCloud& changes, const PointCloud& more);

/// A top view and an oblique view of \p changes (point splats, z-buffer, legend with each interval's
/// colour and \p interval_labels[i - 1]) as PNG files.
void renderChanges(const PointCloud& changes, const std::vector<std::string>& interval_labels,
                   const std::string& top_png, const std::string& oblique_png);

}  // namespace volchange::cli
