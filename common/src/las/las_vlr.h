#pragma once
// Variable-length records (VLRs after the header, EVLRs after the points) as bytes. Private to
// volchange_common.

#include <volchange/common/las_io.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::las {

bool isRecord(const LasVlr& vlr, const char* user_id, std::uint16_t record_id);

/// The VLRs in \p region (from the end of the header to the start of the point data). A VLR whose
/// header or data would run past the region ends the list with a warning: the point data offset is the
/// one count the file cannot get wrong without the points being unreadable.
std::vector<LasVlr> decodeVlrs(const std::uint8_t* region, std::size_t size, std::uint32_t count,
                               std::vector<std::string>& warnings);

/// User ID, record ID and description of a VLR header (54 bytes) or EVLR header (60 bytes), and the
/// length of the data that follows it.
LasVlr decodeRecordHeader(const std::uint8_t* bytes, bool extended, std::uint64_t& data_length);

/// Appends the record, header and data, as a VLR or (vlr.extended) an EVLR.
void appendRecord(const LasVlr& vlr, std::vector<std::uint8_t>& out);
std::size_t recordSize(const LasVlr& vlr);

}  // namespace volchange::las
