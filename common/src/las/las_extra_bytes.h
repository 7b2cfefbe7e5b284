#pragma once
// The extra-bytes VLR (LASF_Spec, record 4): which named values follow the standard point record.
// Private to volchange_common.

#include "las_format.h"

#include <volchange/common/las_io.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::las {

/// The described fields and where each starts, counted from the end of the standard record.
struct ExtraBytesLayout {
  std::vector<LasExtraBytes> fields;
  std::vector<std::size_t> starts;
  std::size_t length = 0;  // bytes per point described, undocumented ones included
};

/// Decodes the VLR's descriptors; undocumented bytes (data type 0) and anything it cannot use are
/// skipped, with a warning.
ExtraBytesLayout decodeExtraBytes(const std::vector<std::uint8_t>& vlr_data, std::vector<std::string>& warnings);

/// The VLR data describing \p fields, one 192-byte descriptor each, in that order.
std::vector<std::uint8_t> encodeExtraBytes(const std::vector<LasExtraBytes>& fields);

/// The extra-bytes data type (1-10) storing a field of \p type unscaled.
std::uint8_t dataTypeFor(FieldType type);

/// The slot reading or writing \p field at \p byte of the record.
Slot extraBytesSlot(const LasExtraBytes& field, std::size_t byte);

}  // namespace volchange::las
