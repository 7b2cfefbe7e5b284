#pragma once
// One value of a FieldType in a binary record, either byte order: memcpy, no aliasing tricks.
// Private to volchange_common (PLY and PCD records).

#include <volchange/common/point_cloud.h>

namespace volchange {

/// True when the machine stores numbers big-endian.
constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

/// The value at \p src, byte-swapped first when \p swap.
double decodeValue(const char* src, FieldType type, bool swap);

/// Stores \p value at \p dst as \p type (integers rounded and clamped to the type's range, NaN as 0),
/// byte-swapped when \p swap.
void encodeValue(char* dst, double value, FieldType type, bool swap);

}  // namespace volchange
