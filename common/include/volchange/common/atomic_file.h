#pragma once
/// \file
/// Write-to-temporary-then-rename, so that a failed write never leaves a half-written output.

#include <functional>
#include <iosfwd>
#include <string>

namespace volchange {

/// Owns a temporary path beside the final one. commit() renames it into place; the destructor removes
/// it if commit() was never reached (an exception on the way out).
class AtomicFile {
 public:
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& tempPath() const { return temp_path_; }
  const std::string& finalPath() const { return final_path_; }
  /// Renames the temporary file over the final path; throws FileError when that fails.
  void commit();

 private:
  std::string final_path_;
  std::string temp_path_;
  bool committed_ = false;
};

/// Opens a binary std::ofstream on a temporary file, calls \p write with it, checks the stream and
/// renames into place. Throws FileError (with the final path) on any failure.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace volchange
