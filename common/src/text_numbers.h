#pragma once
// Text clouds (ascii PLY, XYZ/CSV): splitting lines, parsing numbers without locale or allocation, and
// printing that keeps what the cloud holds without inventing digits. Private to volchange_common.

#include <volchange/common/point_cloud.h>

#include <string>
#include <string_view>
#include <vector>

namespace volchange {

/// Splits \p line on runs of blanks (spaces, tabs, '\r') into \p words, which is cleared first.
void splitOnBlanks(std::string_view line, std::vector<std::string_view>& words);

/// Parses the whole of \p token as a decimal number (a leading '+', "nan" and "inf" accepted).
bool parseNumber(std::string_view token, double& value);

/// Decimal places for the global coordinates of \p cloud: one digit finer than the spacing of its float
/// local coordinates at their largest magnitude (so re-reading gives back the same floats), and never
/// coarser than 0.1 mm.
int coordinateDecimals(const PointCloud& cloud);

/// Appends \p value with \p decimals fixed decimal places.
void appendFixed(std::string& out, double value, int decimals);

/// Appends a field value as its type holds it: integers exactly, float32 and float64 in the shortest
/// form that reads back to the same value.
void appendFieldValue(std::string& out, double value, FieldType type);

}  // namespace volchange
