#include <volchange/common/atomic_file.h>

#include <volchange/common/error.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <unistd.h>

namespace volchange {

namespace {
std::string uniqueSuffix() {
  // pid + a random word: two processes (or two writers in one) never share a temp name.
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char buf[64];
  std::snprintf(buf, sizeof buf, ".tmp.%d.%08llx", static_cast<int>(getpid()),
                static_cast<unsigned long long>(rng() & 0xffffffffULL));
  return buf;
}
}  // namespace

AtomicFile::AtomicFile(std::string final_path)
    : final_path_(std::move(final_path)), temp_path_(final_path_ + uniqueSuffix()) {}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_path_.c_str());
}

void AtomicFile::commit() {
  if (std::rename(temp_path_.c_str(), final_path_.c_str()) != 0)
    throw FileError(final_path_, "", std::string("cannot rename the temporary file into place: ") +
                                         std::strerror(errno));
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary | std::ios::trunc);
    if (!out) throw FileError(path, "", std::string("cannot open for writing: ") + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) throw FileError(path, "", "write failed (disk full?)");
  }
  file.commit();
}

}  // namespace volchange
