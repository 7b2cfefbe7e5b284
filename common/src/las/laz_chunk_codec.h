#pragma once
// One LAZ chunk to and from point records: compressor 2 (point-wise items in one arithmetic stream)
// or 3 (layered). Each thread uses its own codec; a codec's state is reset at every chunk.
// Private to volchange_common.

#include "laz_vlr.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace volchange::laz {

class ChunkDecoder {
 public:
  /// \p vlr must have passed unsupported() for records of \p record_length bytes.
  ChunkDecoder(const LaszipVlr& vlr, std::size_t record_length);
  ~ChunkDecoder();
  /// Decodes \p count points from [begin, end) into \p records (count * record_length bytes). Returns
  /// where the chunk's data ended (the next chunk's start, for a file without a chunk table). Throws
  /// StreamEnd when the data end before the points do.
  const std::uint8_t* decode(const std::uint8_t* begin, const std::uint8_t* end, std::size_t count,
                             std::uint8_t* records);

 private:
  LaszipVlr vlr_;
  std::size_t record_length_;
};

class ChunkEncoder {
 public:
  ChunkEncoder(const LaszipVlr& vlr, std::size_t record_length);
  ~ChunkEncoder();
  /// Appends the chunk of \p count records to \p out.
  void encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out);

 private:
  LaszipVlr vlr_;
  std::size_t record_length_;
};

}  // namespace volchange::laz
