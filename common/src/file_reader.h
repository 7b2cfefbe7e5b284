#pragma once
// Sequential reading of a file through one large buffer, for the PLY and text readers: block copies
// for binary records, zero-copy lines for text. Private to volchange_common.

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace volchange {

class FileReader {
 public:
  /// Throws FileError when the file cannot be opened.
  explicit FileReader(const std::string& path);

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  /// Bytes consumed so far.
  std::uint64_t offset() const { return offset_; }
  std::uint64_t remaining() const { return size_ - offset_; }

  /// Copies the next \p n bytes to \p dst; false (nothing meaningful copied) when the file ends first.
  bool read(void* dst, std::size_t n);
  /// Skips \p n bytes; false when the file ends first.
  bool skip(std::uint64_t n);
  /// The next line without its "\n" or "\r\n"; false at the end of the file. The view stays valid until
  /// the next call. Reading a binary file as text costs at most the file's size in memory.
  bool readLine(std::string_view& line);
  /// Lines returned so far: the number of the last line returned, counting from 1.
  std::uint64_t lineNumber() const { return line_number_; }

 private:
  /// Reads more bytes at the end of the buffer, first moving the unconsumed ones to its front.
  bool refill();

  std::string path_;
  std::ifstream in_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;  // first unconsumed byte in buffer_
  std::size_t end_ = 0;    // one past the last valid byte in buffer_
  std::uint64_t size_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t line_number_ = 0;
};

}  // namespace volchange
