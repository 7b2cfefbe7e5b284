#pragma once
// LAZ compressor 3 (layered, chunked), point formats 6-8: POINT14 v3, RGB14 v3 / RGBNIR14 v3 and
// BYTE14 v3. A chunk holds its first point raw, its point count, the byte length of every layer, then
// the layers: each attribute group in an arithmetic stream of its own, left empty when the attribute
// never changes in the chunk. Up to four coding contexts, one per scanner channel. Private to
// volchange_common.

#include "laz_vlr.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volchange::laz {

class LayeredCodec {
 public:
  /// \p vlr must have passed unsupported() (compressor 3).
  LayeredCodec(const LaszipVlr& vlr, bool decoding);
  /// Decodes \p count points of a chunk in [begin, end) into \p records; returns the chunk's end.
  /// Throws StreamEnd when the data end early.
  const std::uint8_t* decode(const std::uint8_t* begin, const std::uint8_t* end, std::size_t count,
                             std::size_t record_length, std::uint8_t* records);
  /// Appends the chunk of \p count records to \p out.
  void encode(const std::uint8_t* records, std::size_t count, std::size_t record_length, std::vector<std::uint8_t>& out);

 private:
  bool rgb_ = false;
  bool nir_ = false;
  std::size_t extra_ = 0;
  bool decoding_;
};

}  // namespace volchange::laz
