// Malformed LAS: the shared files of ../shared/data/las-bad, and valid files written here and then
// broken byte by byte. Each case is either refused with a FileError naming the file, or read as far
// as it is valid with a warning saying what was skipped; the comment on each says why.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "test_las_fixtures.h"
#include "test_support.h"

#include <chrono>
#include <cmath>
#include <limits>

using namespace volchange;
using namespace volchange::test;

namespace {

/// A valid LAS 1.4 file of \p n points, format 1, as bytes.
std::string validFile(std::size_t n, int minor = 4, int format = 1) {
  PointCloud c = boxCloud(n);
  auto layout = std::make_shared<LasLayout>();
  layout->version_minor = static_cast<std::uint8_t>(minor);
  layout->point_format = static_cast<std::uint8_t>(format);
  c.source.las = layout;
  c.addField("gps_time", FieldType::Float64);
  return lasBytes(c);
}

class LasBad : public ::testing::Test {
 protected:
  Outcome attemptBytes(const std::string& bytes, const ReadOptions& options = {}) {
    const std::string path = dir_.file("bad.las");
    writeBytes(path, bytes);
    return attempt(path, options);
  }
  TempDir dir_;
};

}  // namespace

TEST(LasBadShared, EachFileIsRefusedOrReadAsFarAsValid) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las-bad");

  // The header claims 1,065 points and the file ends at the point data: refused, because an empty
  // cloud from a truncated transfer would pass for "everything was removed" in a change analysis.
  const Outcome none = attempt(dir + "/1.2-no-points.las");
  EXPECT_TRUE(none.refused);
  EXPECT_NE(none.message.find("1.2-no-points.las: point data: the header announces 1065 points"), std::string::npos)
      << none.message;

  // A VLR count of ~1e9 with the point data right after the header: no VLR can be there, so the count
  // is ignored with a warning; the points are fine. The last of the 719 announced records is 6 bytes
  // short, so 718 are read and the truncation is reported.
  const Outcome garbage = attempt(dir + "/garbage_nVariableLength.las");
  ASSERT_FALSE(garbage.refused) << garbage.message;
  EXPECT_EQ(garbage.cloud.size(), 718u);
  EXPECT_TRUE(garbage.cloud.source.las->vlrs.empty());
  EXPECT_TRUE(anyWarningHas(garbage.cloud, "VLRs but only 0 fit"));
  EXPECT_TRUE(anyWarningHas(garbage.cloud, "holds only 718 complete records"));

  // Three VLRs announced, two present before the point data: the two are kept, the 10 points read.
  const Outcome vlr = attempt(dir + "/bad_vlr_count.las");
  ASSERT_FALSE(vlr.refused) << vlr.message;
  EXPECT_EQ(vlr.cloud.size(), 10u);
  EXPECT_EQ(vlr.cloud.source.las->vlrs.size(), 2u);
  EXPECT_TRUE(anyWarningHas(vlr.cloud, "announces 3 VLRs but only 2 fit"));

  // Malformed GeoTIFF keys are data of a VLR: never parsed, kept as raw bytes, the points fine.
  const Outcome geotiff = attempt(dir + "/bad-geotiff-keys.las");
  ASSERT_FALSE(geotiff.refused) << geotiff.message;
  EXPECT_EQ(geotiff.cloud.size(), 10u);
  ASSERT_EQ(geotiff.cloud.source.las->vlrs.size(), 3u);
  EXPECT_EQ(geotiff.cloud.source.las->vlrs[0].record_id, 34735);
  EXPECT_EQ(geotiff.cloud.source.las->vlrs[0].data.size(), 72u);

  // A NaN GPS time is a field value, not a coordinate: the point is kept, the NaN too.
  const Outcome nan = attempt(dir + "/gps-time-nan.las");
  ASSERT_FALSE(nan.refused) << nan.message;
  ASSERT_EQ(nan.cloud.size(), 1u);
  EXPECT_TRUE(std::isnan(nan.cloud.field("gps_time")->values[0]));
}

// Shorter than any header: nothing can be read.
TEST_F(LasBad, TruncatedHeaderIsRefused) {
  const Outcome o = attemptBytes(validFile(3).substr(0, 100));
  EXPECT_TRUE(o.refused);
  EXPECT_NE(o.message.find("header"), std::string::npos) << o.message;
}

TEST_F(LasBad, OtherSignatureIsRefused) {
  std::string b = validFile(3);
  b[0] = 'X';
  EXPECT_TRUE(attemptBytes(b).refused);
}

// The compressed flag of the point format byte without the laszip VLR that says how: refused. A laszip
// VLR left in a file whose points are not flagged compressed does not make them compressed.
TEST_F(LasBad, CompressedFlagWithoutLaszipVlrIsRefused) {
  std::string b = validFile(3);
  b[header::kPointFormat] = static_cast<char>(b[header::kPointFormat] | 0x80);
  const Outcome bit = attemptBytes(b);
  EXPECT_TRUE(bit.refused);
  EXPECT_EQ(bit.message, dir_.file("bad.las") +
                             ": header: the point format byte flags compressed (LAZ) points, but no laszip VLR says "
                             "how they are compressed");

  PointCloud c = boxCloud(3);
  auto layout = std::make_shared<LasLayout>();
  layout->vlrs.push_back({"laszip encodeX", 22204, "by laszip", std::vector<std::uint8_t>(34, 0)});
  c.source.las = layout;
  std::string w = lasBytes(c);
  ASSERT_EQ(peek<std::uint32_t>(w, header::kVlrCount), 1u);
  const std::size_t user_id_at = peek<std::uint16_t>(w, header::kHeaderSize) + 2;
  ASSERT_EQ(w.substr(user_id_at, 14), "laszip encodeX");
  w[user_id_at + 13] = 'd';
  const Outcome stale = attemptBytes(w);
  ASSERT_FALSE(stale.refused) << stale.message;
  EXPECT_EQ(stale.cloud.size(), 3u);
}

TEST_F(LasBad, RecordLengthShorterThanTheFormatIsRefused) {
  std::string b = validFile(3);
  poke<std::uint16_t>(b, header::kRecordLength, 20);  // format 1 needs 28
  const Outcome o = attemptBytes(b);
  EXPECT_TRUE(o.refused);
  EXPECT_NE(o.message.find("record length 20 is shorter than the 28 bytes"), std::string::npos) << o.message;
}

TEST_F(LasBad, PointDataOffsetPastTheFileIsRefused) {
  std::string b = validFile(3);
  poke<std::uint32_t>(b, header::kOffsetToPoints, 1u << 30);
  const Outcome o = attemptBytes(b);
  EXPECT_TRUE(o.refused);
  EXPECT_NE(o.message.find("past the end"), std::string::npos) << o.message;
}

TEST_F(LasBad, NonFiniteScaleIsRefused) {
  std::string b = validFile(3);
  poke<double>(b, header::kScale + 8, std::numeric_limits<double>::quiet_NaN());
  const Outcome o = attemptBytes(b);
  EXPECT_TRUE(o.refused);
  EXPECT_NE(o.message.find("Y scale factor"), std::string::npos) << o.message;
}

TEST_F(LasBad, UnknownVersionAndFormatAreRefused) {
  std::string b = validFile(3);
  b[24] = 2;
  EXPECT_NE(attemptBytes(b).message.find("LAS version 2.4 is not supported"), std::string::npos);
  b = validFile(3);
  b[header::kPointFormat] = 11;
  EXPECT_NE(attemptBytes(b).message.find("point format 11 is not defined"), std::string::npos);
}

// Counts larger than the file: the points that are whole are read (the partial record is not), with a
// warning; nothing is allocated for the claimed count.
TEST_F(LasBad, CountsBeyondTheFileReadWhatIsThere) {
  std::string b = validFile(50);
  poke<std::uint64_t>(b, header::kCount14, std::uint64_t{1} << 60);
  Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 50u);
  EXPECT_TRUE(anyWarningHas(o.cloud, "holds only 50 complete records"));

  b = validFile(50, 2);
  b.resize(b.size() - 10);  // the last record cut
  o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 49u);
}

// LAS 1.4 readers use the legacy count when the 64-bit one is zero.
TEST_F(LasBad, ZeroLas14CountFallsBackToTheLegacyCount) {
  std::string b = validFile(20);
  ASSERT_EQ(peek<std::uint64_t>(b, header::kCount14), 20u);
  poke<std::uint64_t>(b, header::kCount14, 0);
  const Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 20u);
}

// A VLR whose length runs into the point data: the point data offset still places the points, so they
// are read; the VLR is dropped with a warning.
TEST_F(LasBad, VlrRunningIntoThePointsIsSkippedWithAWarning) {
  PointCloud c = boxCloud(5);
  auto layout = std::make_shared<LasLayout>();
  layout->vlrs.push_back({"someone", 7, "a note", std::vector<std::uint8_t>(40, 1)});
  c.source.las = layout;
  std::string b = lasBytes(c);
  const std::size_t length_at = peek<std::uint16_t>(b, header::kHeaderSize) + 20;
  poke<std::uint16_t>(b, length_at, 60000);
  const Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 5u);
  EXPECT_TRUE(o.cloud.source.las->vlrs.empty());
  EXPECT_TRUE(anyWarningHas(o.cloud, "run past the point data"));
}

// An EVLR count of 4e9 after a small file must end at the file's end, not loop or allocate.
TEST_F(LasBad, HugeEvlrCountEndsAtTheEndOfTheFile) {
  std::string b = validFile(5);
  poke<std::uint64_t>(b, header::kEvlrStart, b.size());
  poke<std::uint32_t>(b, header::kEvlrCount, 4000000000u);
  const Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 5u);
  EXPECT_TRUE(anyWarningHas(o.cloud, "only 0 fit in the file"));
}

// An extra-bytes VLR describing more bytes than the record holds: the fields past the record are
// skipped with a warning (reading them would read the next point).
TEST_F(LasBad, ExtraBytesPastTheRecordAreSkipped) {
  PointCloud c = boxCloud(4);
  c.addField("a", FieldType::Float32).values = {1, 2, 3, 4};
  c.addField("b", FieldType::Float64).values = {5, 6, 7, 8};
  std::string b = lasBytes(c);
  poke<std::uint16_t>(b, header::kRecordLength, static_cast<std::uint16_t>(peek<std::uint16_t>(b, header::kRecordLength) - 8));
  poke<std::uint64_t>(b, header::kCount14, 4);
  poke<std::uint32_t>(b, header::kLegacyCount, 4);
  const Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_TRUE(o.cloud.field("a"));
  EXPECT_FALSE(o.cloud.field("b"));
  EXPECT_TRUE(anyWarningHas(o.cloud, "'b' lies past"));
}

// Coordinates that overflow double (a finite but absurd scale): skipped and counted, or refused
// naming the point when skipping is not allowed.
TEST_F(LasBad, InfiniteCoordinatesAreSkippedOrRefusedByOption) {
  PointCloud c = boxCloud(6);
  for (auto& p : c.points) p.x() = 0.0f;  // 0 * 1e305 stays finite
  c.points[3].x() = 20.0f;  // the largest X, the one that overflows
  c.addField("intensity", FieldType::UInt16).values = {10, 11, 12, 13, 14, 15};
  std::string b = lasBytes(c);
  poke<double>(b, header::kScale, 1e305);
  Outcome o = attemptBytes(b);
  ASSERT_FALSE(o.refused) << o.message;
  EXPECT_EQ(o.cloud.size(), 5u);
  EXPECT_EQ(o.cloud.field("gps_time"), nullptr);
  EXPECT_TRUE(anyWarningHas(o.cloud, "skipped 1 point with a NaN or infinite coordinate (the first: point 3)"));
  ASSERT_TRUE(o.cloud.field("intensity"));  // fields stay aligned with the points
  EXPECT_EQ(o.cloud.field("intensity")->values, (std::vector<double>{10, 11, 12, 14, 15}));

  ReadOptions strict;
  strict.skip_invalid_points = false;
  o = attemptBytes(b, strict);
  EXPECT_TRUE(o.refused);
  EXPECT_NE(o.message.find("point 3"), std::string::npos) << o.message;
}
