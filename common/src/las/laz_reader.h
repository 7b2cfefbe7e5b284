#pragma once
// The point records of a LAZ file: the chunk table read and checked against the file, then the chunks
// decompressed a batch at a time, the chunks of a batch on several threads (each chunk is
// independent), so that memory holds one batch of compressed and decoded records, not the file.
// Private to volchange_common.

#include "las_file.h"
#include "las_header.h"
#include "laz_vlr.h"

#include <cstdint>
#include <future>
#include <memory>
#include <string>
#include <vector>

namespace volchange::laz {

class LazRecords final : public las::RecordSource {
 public:
  /// Checks \p vlr and the chunk table against \p file; throws FileError naming the file and what is
  /// wrong, or records in \p warnings what it worked around. \p announced: the header's point count.
  LazRecords(las::LasFile& file, const las::Header& header, const LaszipVlr& vlr, std::uint64_t announced,
             int threads, std::vector<std::string>& warnings);
  /// The points the chunks hold (the header's count unless the chunks hold fewer).
  std::uint64_t count() const { return count_; }
  /// Where the compressed points end (the end of the chunk table when there is one).
  std::uint64_t dataEnd() const { return data_end_; }
  std::size_t next(const std::uint8_t*& records) override;

 private:
  struct Chunk {
    std::uint64_t start = 0;  // file offset
    std::uint64_t bytes = 0;  // 0: unknown (no chunk table), decoded where the previous one ended
    std::uint64_t points = 0;
    std::uint64_t first_point = 0;
  };
  void readChunkTable(std::uint64_t table_offset, std::uint64_t region_end, std::uint64_t announced,
                      std::vector<std::string>& warnings);
  void planSequential(std::uint64_t region_end, std::uint64_t announced);
  std::string chunkName(std::size_t c) const;
  /// Reads the next batch of chunks into batches_[slot] and starts decoding it on other threads;
  /// false when no chunk is left.
  bool startBatch(int slot);
  std::size_t nextSequential(const std::uint8_t*& records);

  /// A batch of chunks: compressed as read, and decoded (in the background while the caller works
  /// through the previous batch).
  struct Batch {
    std::vector<std::uint8_t> compressed;
    std::unique_ptr<std::uint8_t[]> records;  // not zero-filled: every byte is decoded
    std::size_t capacity = 0;
    std::size_t points = 0;
    std::future<void> decoded;
  };

  las::LasFile& file_;
  LaszipVlr vlr_;
  std::size_t record_length_;
  int threads_;
  std::uint64_t data_start_ = 0;  // the first chunk's start
  std::uint64_t data_end_ = 0;
  std::uint64_t count_ = 0;
  std::vector<Chunk> chunks_;
  std::size_t next_chunk_ = 0;
  std::vector<std::uint8_t> compressed_;  // without a chunk table: the whole compressed region
  std::vector<std::uint8_t> records_;
  std::uint64_t sequential_at_ = 0;  // without a chunk table: where the next chunk starts
  bool started_ = false;
  bool pending_ = false;
  int current_ = 0;
  Batch batches_[2];  // last: destroyed (a pending decoding joined) before what it uses
};

}  // namespace volchange::laz
