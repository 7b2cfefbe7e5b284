#pragma once
/// \file
/// The one exception type volchange throws: a message that says what is wrong and where.

#include <stdexcept>
#include <string>

namespace volchange {

/// Raised for bad input, bad options and failed I/O. what() is a complete one-line message,
/// "FILE: WHERE: WHAT" when a file is involved, so a CLI can print it as it is.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// An error about a file. \p where is a location inside it ("header", "line 12", "point 1045",
/// "VLR 3", "byte 227"); it may be empty.
class FileError : public Error {
 public:
  FileError(const std::string& path, const std::string& where, const std::string& what)
      : Error(path + ": " + (where.empty() ? std::string() : where + ": ") + what),
        path_(path), where_(where) {}
  const std::string& path() const { return path_; }
  const std::string& where() const { return where_; }

 private:
  std::string path_;
  std::string where_;
};

}  // namespace volchange
