#pragma once
// What every test needs: a fresh temporary folder, the shared data (skipping cleanly without it),
// and running the CLI as a user would.

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace volchange::test {

/// A folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// ../shared/data/<sub> beside the checkout, or "" when absent (the caller then GTEST_SKIP()s).
std::string sharedData(const std::string& sub);

/// Skips the current test with a message when ../shared/data/<sub> is absent.
#define VOLCHANGE_REQUIRE_SHARED(var, sub)                                              \
  const std::string var = ::volchange::test::sharedData(sub);                           \
  if (var.empty()) GTEST_SKIP() << "../shared/data/" << (sub) << " is absent: skipped"

/// A file of the source tree (sample_data/..., tests/...).
std::string sourcePath(const std::string& relative);

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  double seconds = 0.0;
};

/// Runs build/bin/volchange with \p args (no shell: arguments are passed as they are).
RunResult runVolchange(const std::vector<std::string>& args);
/// Runs any program with arguments, capturing stdout and stderr.
RunResult runProgram(const std::string& program, const std::vector<std::string>& args);

/// The whole content of a file.
std::string readText(const std::string& path);

}  // namespace volchange::test
