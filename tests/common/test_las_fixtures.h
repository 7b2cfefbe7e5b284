#pragma once
// Shared by the LAS tests: LAS files as bytes (written, then patched to break them), and the header
// fields decoded straight from the bytes, independently of the reader under test.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace volchange::test {

inline std::string lasBytes(const PointCloud& cloud, const WriteOptions& options = {}) {
  std::ostringstream out(std::ios::binary);
  writeLas(out, cloud, options);
  return out.str();
}

inline void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Little-endian value at byte \p at (the tests run on little-endian hosts, as LAS files are).
template <typename T>
T peek(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

template <typename T>
void poke(std::string& bytes, std::size_t at, T v) {
  std::memcpy(bytes.data() + at, &v, sizeof v);
}

/// Public header offsets of the LAS specification (1.0-1.4).
namespace header {
constexpr std::size_t kVersionMinor = 25, kHeaderSize = 94, kOffsetToPoints = 96, kVlrCount = 100,
                      kPointFormat = 104, kRecordLength = 105, kLegacyCount = 107, kLegacyByReturn = 111,
                      kScale = 131, kOffset = 155, kMaxX = 179, kMinX = 187, kEvlrStart = 235, kEvlrCount = 243,
                      kCount14 = 247, kByReturn14 = 255;
}

/// A cloud of \p n points in a small box at \p origin (global), unshifted local coordinates made
/// exactly representable so that any scale down to 1/1024 round-trips them.
inline PointCloud boxCloud(std::size_t n, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  PointCloud c;
  c.shift = origin;
  for (std::size_t i = 0; i < n; ++i)
    c.points.emplace_back(static_cast<float>(i % 97) * 0.25f, static_cast<float>(i % 89) * 0.5f,
                          static_cast<float>(i % 13) * 0.125f);
  return c;
}

/// What reading a malformed file gave: a cloud, or the FileError's message.
struct Outcome {
  bool refused = false;
  std::string message;
  PointCloud cloud;
  double seconds = 0.0;
};

/// Reads \p path, catching only FileError: anything else (bad_alloc, a crash) fails the test, and so
/// does a read slower than \p limit_seconds (a hang).
inline Outcome attempt(const std::string& path, const ReadOptions& options = {}, double limit_seconds = 1.0) {
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  try {
    o.cloud = readLas(path, options);
  } catch (const FileError& e) {
    o.refused = true;
    o.message = e.what();
    EXPECT_EQ(e.path(), path);
  }
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(o.seconds, limit_seconds) << path;
  return o;
}

inline bool anyWarningHas(const PointCloud& c, const std::string& text) {
  for (const auto& w : c.source.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace volchange::test
