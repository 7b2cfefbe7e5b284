#pragma once
// The laszip VLR ("laszip encoded", 22204): how a LAZ file's points are compressed (compressor,
// chunk size, and the items a point record is cut into). Private to volchange_common.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::laz {

const char* const kLaszipUserId = "laszip encoded";
constexpr std::uint16_t kLaszipRecordId = 22204;
/// The chunk size of a file whose chunks each say their point count (COPC, for one).
constexpr std::uint32_t kVariableChunkSize = 0xFFFFFFFFu;
/// LASzip's (and volchange's) points per chunk when writing.
constexpr std::uint32_t kDefaultChunkSize = 50000;

enum ItemType : std::uint16_t {
  kByte = 0,
  kPoint10 = 6,
  kGpsTime11 = 7,
  kRgb12 = 8,
  kWavepacket13 = 9,
  kPoint14 = 10,
  kRgb14 = 11,
  kRgbNir14 = 12,
  kWavepacket14 = 13,
  kByte14 = 14,
};

struct Item {
  std::uint16_t type = 0;
  std::uint16_t size = 0;
  std::uint16_t version = 0;
};

struct LaszipVlr {
  /// 1 point-wise (not chunked), 2 point-wise chunked, 3 layered chunked.
  std::uint16_t compressor = 2;
  std::uint16_t coder = 0;  // 0: arithmetic, the only one defined
  std::uint8_t version_major = 3;
  std::uint8_t version_minor = 4;
  std::uint16_t version_revision = 3;
  std::uint32_t options = 0;
  std::uint32_t chunk_size = kDefaultChunkSize;
  std::vector<Item> items;
};

/// Decodes the VLR's data; on a malformed record returns false with what is wrong in \p error.
bool decodeLaszipVlr(const std::vector<std::uint8_t>& data, LaszipVlr& vlr, std::string& error);
std::vector<std::uint8_t> encodeLaszipVlr(const LaszipVlr& vlr);

/// The compression LASzip writes for point \p format with \p extra_bytes extra bytes per record:
/// compressor 2 with POINT10/GPSTIME11/RGB12/BYTE v2 for formats 0-3, compressor 3 with
/// POINT14/RGB14/RGBNIR14/BYTE14 v3 for 6-8. Formats it cannot write (4, 5, 9, 10) give no items.
LaszipVlr laszipVlrFor(int format, std::size_t extra_bytes);

/// "POINT10 v2" and the like, for messages.
std::string itemName(const Item& item);

/// Why this reader cannot decode \p vlr's points as records of \p record_length bytes of point
/// \p format, or empty when it can.
std::string unsupported(const LaszipVlr& vlr, int format, std::size_t record_length);

}  // namespace volchange::laz
