#include "laz_chunk_table.h"

#include "las_format.h"
#include "laz_arithmetic.h"

namespace volchange::laz {

bool decodeChunkTable(const std::uint8_t* data, std::size_t size, std::uint32_t chunks, bool variable,
                      std::uint32_t chunk_size, std::vector<ChunkEntry>& out, std::string& error) {
  out.clear();
  if (chunks == 0) return true;
  out.reserve(chunks);  // the caller bounded chunks by the file's size
  try {
    Decoder dec(data, data + size);
    IntegerCoder ic(32, 2, true);
    std::int32_t points = 0, bytes = 0;
    for (std::uint32_t i = 0; i < chunks; ++i) {
      ChunkEntry e;
      if (variable) {
        points = ic.decompress(dec, points, 0);
        e.points = static_cast<std::uint32_t>(points);
      } else {
        e.points = chunk_size;
      }
      bytes = ic.decompress(dec, bytes, 1);
      e.bytes = static_cast<std::uint32_t>(bytes);
      out.push_back(e);
    }
  } catch (const StreamEnd&) {
    error = "the chunk table ends after " + std::to_string(out.size()) + " of its " + std::to_string(chunks) + " entries";
    return false;
  }
  return true;
}

std::vector<std::uint8_t> encodeChunkTable(const std::vector<ChunkEntry>& chunks, bool variable) {
  std::vector<std::uint8_t> out(8);
  las::storeLE(out.data(), std::uint32_t{0});
  las::storeLE(out.data() + 4, static_cast<std::uint32_t>(chunks.size()));
  if (chunks.empty()) return out;
  Encoder enc(out);
  IntegerCoder ic(32, 2, false);
  std::int32_t points = 0, bytes = 0;
  for (const ChunkEntry& e : chunks) {
    if (variable) {
      ic.compress(enc, points, static_cast<std::int32_t>(e.points), 0);
      points = static_cast<std::int32_t>(e.points);
    }
    ic.compress(enc, bytes, static_cast<std::int32_t>(e.bytes), 1);
    bytes = static_cast<std::int32_t>(e.bytes);
  }
  enc.done();
  return out;
}

}  // namespace volchange::laz
