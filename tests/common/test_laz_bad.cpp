// Malformed LAZ: valid files written here, then broken. Each is refused with one FileError naming the
// file and the chunk or table at fault, or read as far as it is valid with a warning; never a crash, a
// hang or an allocation the file does not warrant. The mutation test at the end breaks bytes at random.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "test_las_fixtures.h"
#include "test_support.h"

#include <random>

using namespace volchange;
using namespace volchange::test;

namespace {

/// Reads \p bytes written as a file (a 120,000-point LAZ decodes in ~0.2 s: 2 s is a hang).
Outcome attempt(const TempDir& dir, const std::string& bytes) {
  const std::string path = dir.file("bad.laz");
  writeBytes(path, bytes);
  return volchange::test::attempt(path, {}, 2.0);
}

/// A valid LAZ of \p n points (format 1 in LAS 1.2, or 7 in LAS 1.4), as bytes.
std::string validLaz(std::size_t n, int format = 1) {
  PointCloud c = boxCloud(n, {5000.0, 6000.0, 10.0});
  auto layout = std::make_shared<LasLayout>();
  layout->point_format = static_cast<std::uint8_t>(format);
  layout->version_minor = format >= 6 ? 4 : 2;
  c.source.las = layout;
  ScalarField& t = c.addField("gps_time", FieldType::Float64);
  ScalarField& intensity = c.addField("intensity", FieldType::UInt16);
  for (std::size_t i = 0; i < n; ++i) {
    t.values[i] = 1000.0 + 0.001 * static_cast<double>(i);
    intensity.values[i] = static_cast<double>((i * 31) % 700);
  }
  if (format == 7)
    for (const char* name : {"red", "green", "blue"}) {
      ScalarField& f = c.addField(name, FieldType::UInt16);
      for (std::size_t i = 0; i < n; ++i) f.values[i] = static_cast<double>((i * 13) % 65536);
    }
  std::ostringstream out(std::ios::binary);
  writeLaz(out, c, {});
  return out.str();
}

std::uint64_t tableOffset(const std::string& b) {
  return peek<std::uint64_t>(b, peek<std::uint32_t>(b, header::kOffsetToPoints));
}

/// Where the laszip VLR's data start (the writer puts it last among the VLRs).
std::size_t laszipData(const std::string& b) {
  std::size_t at = peek<std::uint16_t>(b, header::kHeaderSize);
  for (std::uint32_t i = 0; i < peek<std::uint32_t>(b, header::kVlrCount); ++i) {
    if (b.compare(at + 2, 14, "laszip encoded") == 0) return at + 54;
    at += 54 + peek<std::uint16_t>(b, at + 20);
  }
  return 0;
}

}  // namespace

TEST(LazBad, ValidFileReads) {
  TempDir dir;
  const Outcome o = attempt(dir, validLaz(120000));
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 120000u);
  EXPECT_TRUE(o.cloud.source.warnings.empty());
}

// The file cut inside its last chunk: the chunk table is gone too, so the chunks are decoded one
// after the other until the cut one, which is named.
TEST(LazBad, TruncatedChunkIsNamed) {
  TempDir dir;
  const std::string b = validLaz(120000);
  const Outcome o = attempt(dir, b.substr(0, tableOffset(b) - 200));
  ASSERT_TRUE(o.refused);
  EXPECT_NE(o.message.find("chunk 2 (points 100000-119999"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("end before its 20000 points"), std::string::npos) << o.message;
}

// A chunk table offset past the end: fixed-size chunks are found one after the other, with a warning.
TEST(LazBad, ChunkTablePastTheFileIsWorkedAroundForFixedChunks) {
  TempDir dir;
  std::string b = validLaz(120000);
  poke<std::uint64_t>(b, peek<std::uint32_t>(b, header::kOffsetToPoints), b.size() + 1000);
  const Outcome o = attempt(dir, b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 120000u);
  EXPECT_TRUE(anyWarningHas(o.cloud, "lies outside the")) << o.cloud.source.warnings.at(0);
}

// A table that lists more chunks than the data can hold is not allocated for; variable-size chunks
// cannot be found without it.
TEST(LazBad, ImpossibleChunkCountWithVariableChunksIsRefused) {
  TempDir dir;
  std::string b = validLaz(1000);
  poke<std::uint32_t>(b, laszipData(b) + 12, 0xFFFFFFFFu);  // variable-size chunks
  poke<std::uint32_t>(b, tableOffset(b) + 4, 2000000000u);
  const Outcome o = attempt(dir, b);
  ASSERT_TRUE(o.refused);
  EXPECT_NE(o.message.find("chunk table: it lists 2000000000 chunks"), std::string::npos) << o.message;
}

TEST(LazBad, UnknownCompressorOrItemVersionIsRefusedNamingIt) {
  TempDir dir;
  std::string b = validLaz(100);
  std::string v = b;
  poke<std::uint16_t>(v, laszipData(v), 7);
  EXPECT_NE(attempt(dir, v).message.find("laszip VLR: the laszip VLR names compressor 7"), std::string::npos);
  v = b;
  poke<std::uint16_t>(v, laszipData(v) + 34 + 4, 9);  // POINT10 v9
  const Outcome o = attempt(dir, v);
  ASSERT_TRUE(o.refused);
  EXPECT_NE(o.message.find("POINT10 v9 (20 bytes) is not supported"), std::string::npos) << o.message;
  v = validLaz(100, 7);
  poke<std::uint16_t>(v, laszipData(v) + 34 + 6 + 4, 2);  // RGB14 v2
  EXPECT_NE(attempt(dir, v).message.find("RGB14 v2"), std::string::npos);
}

// The header announcing more points than the chunks hold (fixed-size chunks: the last one then looks
// short of points) is refused naming the chunk that ends early, in LAS 1.2 and in 1.4's 64-bit count.
TEST(LazBad, LyingPointCountIsNamed) {
  TempDir dir;
  std::string b = validLaz(120000);
  poke<std::uint32_t>(b, header::kLegacyCount, 130000);
  const Outcome more = attempt(dir, b);
  ASSERT_TRUE(more.refused);
  EXPECT_NE(more.message.find("chunk 2 (points 100000-129999"), std::string::npos) << more.message;

  b = validLaz(120000, 7);
  poke<std::uint64_t>(b, header::kCount14, 200000);
  const Outcome beyond = attempt(dir, b);
  ASSERT_TRUE(beyond.refused);
  EXPECT_NE(beyond.message.find("chunk 2 (points 100000-149999"), std::string::npos) << beyond.message;
}

// Random damage: single bytes overwritten anywhere, and the file cut anywhere. Every outcome is a
// cloud or a FileError, quickly.
TEST(LazBad, RandomMutationsAreReadOrRefused) {
  TempDir dir;
  const std::string b = validLaz(3000, 7);
  std::mt19937 rng(20);
  std::uniform_int_distribution<std::size_t> where(0, b.size() - 1);
  int refused = 0, read = 0;
  for (int k = 0; k < 150; ++k) {
    std::string m = b;
    if (k % 3 == 0) {
      m.resize(where(rng));
    } else {
      m[where(rng)] = static_cast<char>(rng());
    }
    const Outcome o = attempt(dir, m);
    (o.refused ? refused : read) += 1;
    if (o.refused) EXPECT_EQ(o.message.find('\n'), std::string::npos);
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(read, 0);
}
