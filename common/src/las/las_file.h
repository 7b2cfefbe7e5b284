#pragma once
// A LAS/LAZ file opened for random-access reads whose failures name the file and the place, and the
// source of point records the reader decodes from (plain for LAS, decompressed for LAZ). Private to
// volchange_common.

#include <volchange/common/error.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

namespace volchange::las {

class LasFile {
 public:
  explicit LasFile(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
    in_.seekg(0, std::ios::end);
    size_ = static_cast<std::uint64_t>(in_.tellg());
  }
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

  /// Reads [at, at + n), which the caller has checked lies within the file.
  void read(std::uint64_t at, void* dst, std::size_t n, const std::string& where) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    if (!in_ || static_cast<std::size_t>(in_.gcount()) != n)
      throw FileError(path_, where, "read error at byte " + std::to_string(at));
  }

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw FileError(path_, where, what);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

/// Point records in file order, a batch at a time.
class RecordSource {
 public:
  virtual ~RecordSource() = default;
  /// The next batch: sets \p records to its first record and returns how many it holds (0 at the end).
  /// The batch stays valid until the next call.
  virtual std::size_t next(const std::uint8_t*& records) = 0;
};

}  // namespace volchange::las
