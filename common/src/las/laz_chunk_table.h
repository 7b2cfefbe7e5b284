#pragma once
// The chunk table of a LAZ file: after the chunks, a 4-byte version (0), a 4-byte chunk count, then
// per chunk its point count (variable-size chunks only) and its byte length, each coded as an integer
// correction to the previous chunk's. It makes chunks independent: they can be decoded in parallel.
// Private to volchange_common.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace volchange::laz {

struct ChunkEntry {
  std::uint64_t points = 0;
  std::uint64_t bytes = 0;
};

/// Decodes \p chunks entries from the coded part of a table (\p data, \p size: what follows its 8-byte
/// head up to the end of the file). Fixed-size chunks (\p variable false) get \p chunk_size points each;
/// the caller trims the last. Returns false with what is wrong in \p error when the data end early.
bool decodeChunkTable(const std::uint8_t* data, std::size_t size, std::uint32_t chunks, bool variable,
                      std::uint32_t chunk_size, std::vector<ChunkEntry>& out, std::string& error);

/// The whole table, head included.
std::vector<std::uint8_t> encodeChunkTable(const std::vector<ChunkEntry>& chunks, bool variable);

}  // namespace volchange::laz
