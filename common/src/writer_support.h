#pragma once
// Rules every cloud writer follows, in one place so the formats agree. Private to volchange_common.

#include <volchange/common/point_cloud.h>

#include <string>

namespace volchange {

/// Throws volchange::Error (naming \p writer) when a field's value count differs from the point count.
void requireFieldSizesMatch(const PointCloud& cloud, const char* writer);

/// True when x, y, z must go out as double: the cloud is shifted (a float cannot hold its global
/// coordinates) or its source stored them as double.
bool needsDoubleCoordinates(const PointCloud& cloud);

/// \p name with every blank or control character (and \p also, if given) replaced by '_', so that a header
/// that splits on blanks (PLY, PCD, text) gives back the same names; "field" when empty.
std::string singleWordName(const std::string& name, char also = '\0');

}  // namespace volchange
