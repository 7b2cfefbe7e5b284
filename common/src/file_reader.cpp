#include "file_reader.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace volchange {

namespace {
// Large enough that a disk read is never the per-record cost, small enough to stay in L2/L3.
constexpr std::size_t kBufferSize = std::size_t{1} << 20;
}  // namespace

FileReader::FileReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  in_.seekg(0, std::ios::end);
  const std::streamoff size = in_.tellg();
  in_.seekg(0, std::ios::beg);
  if (size < 0 || !in_) throw FileError(path, "", "cannot tell the file's size (not a regular file?)");
  size_ = static_cast<std::uint64_t>(size);
  buffer_.resize(kBufferSize);
}

bool FileReader::refill() {
  if (begin_ > 0) {
    std::copy(buffer_.begin() + static_cast<std::ptrdiff_t>(begin_), buffer_.begin() + static_cast<std::ptrdiff_t>(end_),
              buffer_.begin());
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);  // one line longer than the buffer
  in_.read(buffer_.data() + end_, static_cast<std::streamsize>(buffer_.size() - end_));
  const auto got = static_cast<std::size_t>(in_.gcount());
  end_ += got;
  return got > 0;
}

bool FileReader::read(void* dst, std::size_t n) {
  if (n > remaining()) return false;
  char* out = static_cast<char*>(dst);
  const std::size_t buffered = std::min(n, end_ - begin_);
  std::memcpy(out, buffer_.data() + begin_, buffered);
  begin_ += buffered;
  offset_ += buffered;
  if (buffered == n) return true;
  // Big blocks go straight from the stream to the caller, without the detour through the buffer.
  const std::size_t rest = n - buffered;
  in_.read(out + buffered, static_cast<std::streamsize>(rest));
  if (static_cast<std::size_t>(in_.gcount()) != rest) return false;
  offset_ += rest;
  return true;
}

bool FileReader::skip(std::uint64_t n) {
  if (n > remaining()) return false;
  const std::size_t buffered = static_cast<std::size_t>(std::min<std::uint64_t>(n, end_ - begin_));
  begin_ += buffered;
  offset_ += buffered;
  if (buffered == n) return true;
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset_ + (n - buffered)), std::ios::beg);
  if (!in_) return false;
  offset_ += n - buffered;
  return true;
}

bool FileReader::readLine(std::string_view& line) {
  std::size_t scanned = begin_;
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const char* nl = static_cast<const char*>(std::memchr(buffer_.data() + scanned, '\n', end_ - scanned));
    if (nl) {
      std::size_t len = static_cast<std::size_t>(nl - start);
      const std::size_t consumed = len + 1;
      if (len > 0 && start[len - 1] == '\r') --len;
      line = std::string_view(start, len);
      begin_ += consumed;
      offset_ += consumed;
      ++line_number_;
      return true;
    }
    const std::size_t scanned_rel = end_ - begin_;
    if (!refill()) break;
    scanned = begin_ + scanned_rel;
  }
  if (begin_ == end_) return false;
  // The last line has no newline.
  std::size_t len = end_ - begin_;
  const char* start = buffer_.data() + begin_;
  if (start[len - 1] == '\r') --len;
  line = std::string_view(start, len);
  offset_ += end_ - begin_;
  begin_ = end_;
  ++line_number_;
  return true;
}

}  // namespace volchange
