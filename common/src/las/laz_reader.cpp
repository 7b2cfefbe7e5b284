#include "laz_reader.h"

#include <volchange/common/parallel_for.h>

#include "las_format.h"
#include "laz_arithmetic.h"
#include "laz_chunk_codec.h"
#include "laz_chunk_table.h"

#include <algorithm>

namespace volchange::laz {

namespace {

/// Points decoded per batch: large enough to keep every thread busy on whole chunks, small enough
/// that the batch's records (~40 bytes a point) stay a few tens of MB whatever the file's size.
constexpr std::uint64_t kBatchPoints = 1u << 19;

}  // namespace

LazRecords::LazRecords(las::LasFile& file, const las::Header& h, const LaszipVlr& vlr, std::uint64_t announced,
                       int threads, std::vector<std::string>& warnings)
    : file_(file), vlr_(vlr), record_length_(h.record_length), threads_(threads) {
  const std::string why = unsupported(vlr, h.pointFormat(), h.record_length);
  if (!why.empty()) file.fail("laszip VLR", why);
  // EVLRs follow the points: the compressed data end where they start.
  std::uint64_t region_end = file.size();
  if (h.version_minor >= 4 && h.evlr_count > 0 && h.evlr_start > h.offset_to_points && h.evlr_start < region_end)
    region_end = h.evlr_start;
  data_start_ = std::uint64_t{h.offset_to_points} + 8;
  data_end_ = data_start_;
  if (announced == 0) return;
  if (data_start_ > region_end)
    file.fail("point data", "the file ends at byte " + std::to_string(region_end) +
                                " before the chunk table offset that starts LAZ point data (truncated file?)");
  std::uint8_t b[8];
  file.read(h.offset_to_points, b, 8, "chunk table offset");
  std::int64_t table = las::loadLE<std::int64_t>(b);
  if (table == -1 && file.size() >= data_start_ + 8) {
    // A writer that could not seek back leaves -1 here and the offset in the file's last 8 bytes.
    file.read(file.size() - 8, b, 8, "chunk table offset");
    table = las::loadLE<std::int64_t>(b);
  }
  const bool fixed = vlr.chunk_size != kVariableChunkSize;
  std::string problem;
  if (table < static_cast<std::int64_t>(data_start_) || static_cast<std::uint64_t>(table) + 8 > file.size())
    problem = "the chunk table offset " + std::to_string(table) + " lies outside the " + std::to_string(file.size()) +
              "-byte file";
  if (problem.empty()) {
    try {
      readChunkTable(static_cast<std::uint64_t>(table), region_end, announced, warnings);
      return;
    } catch (const FileError& e) {
      if (!fixed) throw;
      problem = e.what();
      problem = problem.substr(std::min(problem.size(), file.path().size() + 2));
    }
  }
  if (!fixed) file.fail("chunk table", problem + "; chunks of variable size cannot be found without it");
  warnings.push_back(problem + ": the chunks were decoded one after the other instead");
  planSequential(std::min<std::uint64_t>(region_end, table > static_cast<std::int64_t>(data_start_) &&
                                                             static_cast<std::uint64_t>(table) < region_end
                                                         ? static_cast<std::uint64_t>(table)
                                                         : region_end),
                 announced);
}

void LazRecords::readChunkTable(std::uint64_t table, std::uint64_t region_end, std::uint64_t announced,
                                std::vector<std::string>& warnings) {
  std::uint8_t head[8];
  file_.read(table, head, 8, "chunk table");
  const std::uint32_t version = las::loadLE<std::uint32_t>(head);
  const std::uint32_t chunks = las::loadLE<std::uint32_t>(head + 4);
  if (version != 0) file_.fail("chunk table", "version " + std::to_string(version) + " is unknown (0 expected)");
  // Every chunk starts with a raw point record: the data cannot hold more chunks than that.
  const std::uint64_t data_bytes = table - data_start_;
  if (chunks > data_bytes / record_length_)
    file_.fail("chunk table", "it lists " + std::to_string(chunks) + " chunks, more than the " +
                                  std::to_string(data_bytes) + " bytes of point data can hold");
  const std::uint64_t table_end = region_end > table ? region_end : file_.size();
  // An entry takes at most ~10 coded bytes: read no more than the entries can use.
  const std::uint64_t coded = std::min<std::uint64_t>(table_end - std::min(table_end, table + 8), 16ull * chunks + 16);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(coded));
  if (!bytes.empty()) file_.read(table + 8, bytes.data(), bytes.size(), "chunk table");
  std::vector<ChunkEntry> entries;
  std::string error;
  const bool variable = vlr_.chunk_size == kVariableChunkSize;
  if (!decodeChunkTable(bytes.data(), bytes.size(), chunks, variable, vlr_.chunk_size, entries, error))
    file_.fail("chunk table", error);

  std::uint64_t at = data_start_, first = 0;
  for (std::uint32_t i = 0; i < chunks; ++i) {
    Chunk c;
    c.start = at;
    c.bytes = entries[i].bytes;
    c.points = entries[i].points;
    c.first_point = first;
    if (c.bytes > table - at)
      file_.fail("chunk table", "chunk " + std::to_string(i) + " is said to span bytes " + std::to_string(at) + "-" +
                                    std::to_string(at + c.bytes) + ", past the chunk table at byte " + std::to_string(table));
    at += c.bytes;
    first += c.points;
    chunks_.push_back(c);
  }
  if (!variable && !chunks_.empty()) {
    // Fixed-size chunks: the last one holds what the header's count leaves it.
    const std::uint64_t before = (chunks_.size() - 1) * std::uint64_t{vlr_.chunk_size};
    if (announced > before && announced - before <= vlr_.chunk_size) chunks_.back().points = announced - before;
    first = before + chunks_.back().points;
  }
  data_end_ = table + 8;
  if (first < announced)
    warnings.push_back("the header announces " + std::to_string(announced) + " points, but the " +
                       std::to_string(chunks) + " chunks of the chunk table hold " + std::to_string(first) +
                       ": read those");
  if (first > announced) {
    warnings.push_back("the chunk table's chunks hold " + std::to_string(first) + " points, more than the " +
                       std::to_string(announced) + " the header announces: read the header's count");
    std::uint64_t left = announced;
    std::size_t keep = 0;
    for (; keep < chunks_.size() && left > 0; ++keep) {
      chunks_[keep].points = std::min(chunks_[keep].points, left);
      left -= chunks_[keep].points;
    }
    chunks_.resize(keep);
    first = announced;
  }
  count_ = first;
}

void LazRecords::planSequential(std::uint64_t region_end, std::uint64_t announced) {
  // Fixed-size chunks follow one another; each is decoded where the previous one ended.
  const std::uint64_t chunk = vlr_.chunk_size;
  for (std::uint64_t first = 0; first < announced; first += chunk) {
    Chunk c;
    c.points = std::min(chunk, announced - first);
    c.first_point = first;
    chunks_.push_back(c);
  }
  count_ = announced;
  sequential_at_ = data_start_;
  data_end_ = region_end;
}

std::string LazRecords::chunkName(std::size_t c) const {
  const Chunk& k = chunks_[c];
  std::string s = "chunk " + std::to_string(c) + " (points " + std::to_string(k.first_point) + "-" +
                  std::to_string(k.first_point + k.points - 1);
  if (k.bytes) s += ", bytes " + std::to_string(k.start) + "-" + std::to_string(k.start + k.bytes);
  return s + ")";
}

std::size_t LazRecords::nextSequential(const std::uint8_t*& records) {
  // Without a chunk table, one chunk at a time from the whole compressed region, read once.
  if (next_chunk_ >= chunks_.size()) return 0;
  if (compressed_.empty() && data_end_ > data_start_) {
    compressed_.resize(static_cast<std::size_t>(data_end_ - data_start_));
    file_.read(data_start_, compressed_.data(), compressed_.size(), "point data");
  }
  const std::size_t c = next_chunk_++;
  const std::uint8_t* begin = compressed_.data() + (sequential_at_ - data_start_);
  records_.resize(static_cast<std::size_t>(chunks_[c].points) * record_length_);
  try {
    const std::uint8_t* end = ChunkDecoder(vlr_, record_length_)
                                  .decode(begin, compressed_.data() + compressed_.size(),
                                          static_cast<std::size_t>(chunks_[c].points), records_.data());
    sequential_at_ += static_cast<std::uint64_t>(end - begin);
  } catch (const StreamEnd&) {
    file_.fail(chunkName(c), "the compressed data end before its " + std::to_string(chunks_[c].points) +
                                 " points (truncated file?)");
  }
  records = records_.data();
  return static_cast<std::size_t>(chunks_[c].points);
}

bool LazRecords::startBatch(int slot) {
  if (next_chunk_ >= chunks_.size()) return false;
  const std::size_t first = next_chunk_;
  // Two chunks per thread: the batch the caller works through overlaps the next one's decoding.
  const std::uint64_t budget =
      std::min<std::uint64_t>(kBatchPoints, 2ull * static_cast<std::uint64_t>(resolveThreads(threads_)) * kDefaultChunkSize);
  std::uint64_t points = 0;
  while (next_chunk_ < chunks_.size() && (points == 0 || points + chunks_[next_chunk_].points <= budget))
    points += chunks_[next_chunk_++].points;
  const std::size_t last = next_chunk_;
  Batch& b = batches_[slot];
  const std::uint64_t from = chunks_[first].start;
  const std::uint64_t to = chunks_[last - 1].start + chunks_[last - 1].bytes;
  b.compressed.resize(static_cast<std::size_t>(to - from));
  if (!b.compressed.empty()) file_.read(from, b.compressed.data(), b.compressed.size(), chunkName(first));
  const std::size_t bytes = static_cast<std::size_t>(points) * record_length_;
  if (b.capacity < bytes) {
    b.records.reset(new std::uint8_t[bytes]);
    b.capacity = bytes;
  }
  b.points = static_cast<std::size_t>(points);
  b.decoded = std::async(std::launch::async, [this, &b, first, last, from] {
    parallelForEach(last - first, 1, threads_, [&](std::size_t i) {
      const std::size_t c = first + i;
      const Chunk& k = chunks_[c];
      const std::uint8_t* begin = b.compressed.data() + (k.start - from);
      std::uint8_t* out = b.records.get() + (k.first_point - chunks_[first].first_point) * record_length_;
      try {
        ChunkDecoder(vlr_, record_length_).decode(begin, begin + k.bytes, static_cast<std::size_t>(k.points), out);
      } catch (const StreamEnd&) {
        file_.fail(chunkName(c), "the compressed data end before its " + std::to_string(k.points) +
                                     " points (truncated or corrupt chunk)");
      }
    });
  });
  return true;
}

std::size_t LazRecords::next(const std::uint8_t*& records) {
  if (sequential_at_ != 0) return nextSequential(records);
  if (!started_) {
    started_ = true;
    pending_ = startBatch(current_);
  }
  if (!pending_) return 0;
  Batch& b = batches_[current_];
  b.decoded.get();
  records = b.records.get();
  // The following batch decodes while the caller works through this one.
  current_ ^= 1;
  pending_ = startBatch(current_);
  return b.points;
}

}  // namespace volchange::laz
