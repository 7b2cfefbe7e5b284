#pragma once
/// \file
/// Text clouds: XYZ / TXT / CSV / ASC, whitespace- or comma-separated, optional header line naming
/// the columns (x, y, z first unless named otherwise; the other columns become scalar fields).

#include <volchange/common/cloud_io.h>

#include <iosfwd>

namespace volchange {

PointCloud readXyz(const std::string& path, const ReadOptions& options);
/// Writes a header line "x<sep>y<sep>z<sep>field..." then one line per point, global coordinates.
void writeXyz(std::ostream& out, const PointCloud& cloud, char separator);

}  // namespace volchange
