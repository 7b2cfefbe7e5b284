#pragma once
// LAZ compressor 2 (point-wise, chunked), point formats 0-3: the items POINT10 v2, GPSTIME11 v2,
// RGB12 v2 and BYTE v2 (extra bytes), each coded from the previous point's item into one arithmetic
// stream per chunk. The first point of a chunk is stored raw. Private to volchange_common.

#include "laz_arithmetic.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace volchange::laz {

/// One item of a point record: its coding state, reset at each chunk by init(first raw item).
class PointwiseItem {
 public:
  virtual ~PointwiseItem() = default;
  virtual std::size_t size() const = 0;
  virtual void init(const std::uint8_t* first) = 0;
  virtual void decode(Decoder& dec, std::uint8_t* item) = 0;
  virtual void encode(Encoder& enc, const std::uint8_t* item) = 0;
};

/// The item of LASzip's item type \p type (6 POINT10, 7 GPSTIME11, 8 RGB12, 0 BYTE) and version 2, or
/// nullptr for one this reader does not know.
std::unique_ptr<PointwiseItem> makePointwiseItem(int type, int version, std::size_t size, bool decoding);

}  // namespace volchange::laz
