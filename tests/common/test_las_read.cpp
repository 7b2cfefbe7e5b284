// LAS reader against the real files of ../shared/data/las (PDAL's test data). Truth comes from the
// files' own bytes, decoded here independently of the reader, and from what the shared README says.

#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "test_las_fixtures.h"
#include "test_support.h"

#include <cmath>
#include <filesystem>
#include <set>

using namespace volchange;
using namespace volchange::test;

namespace {

PointCloud readShared(const std::string& dir, const std::string& name) {
  return readLas(dir + "/" + name, ReadOptions{});
}

const std::vector<double>& values(const PointCloud& c, const char* name) {
  const ScalarField* f = c.field(name);
  if (!f) throw std::runtime_error(std::string("no field ") + name);
  return f->values;
}

}  // namespace

TEST(LasRead, EveryVersionAndLegacyFormatHoldsTheSamePoint) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const char* names[] = {"1.0_0", "1.0_1", "1.1_0", "1.1_1", "1.2_0", "1.2_1", "1.2_2", "1.2_3"};
  // The one point of these files, decoded by hand from 1.2_3.las: X Y Z = 47069244 460288890 1600 at
  // scale 0.01, return byte 2, class 2, scan angle -13, GPS time 1205902800, RGB 255 12 234.
  const Eigen::Vector3d truth(470692.44, 4602888.90, 16.00);
  PointCloud first;
  for (const char* n : names) {
    SCOPED_TRACE(n);
    ReadOptions opt;
    opt.shift = ShiftPolicy::fixed({470000.0, 4602000.0, 0.0});
    const PointCloud c = readLas(dir + "/" + n + ".las", opt);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_EQ(c.source.format, "las");
    EXPECT_EQ(c.source.version, std::string(n).substr(0, 3));
    EXPECT_TRUE(c.source.double_coordinates);
    ASSERT_TRUE(c.source.las);
    EXPECT_EQ(c.source.las->point_format, n[4] - '0');
    EXPECT_EQ(c.source.las->vlrs.size(), 3u);  // two GeoTIFF keys and a WKT, kept for LAS -> LAS
    const double scale = c.source.las->scale.x();
    // Relative to a shift of 470000 the float keeps 2^-15 m; the file's 1 cm steps survive it.
    EXPECT_LT((c.global(0) - truth).cwiseAbs().maxCoeff(), 1e-4);
    EXPECT_EQ(values(c, "return_number")[0], 2);
    EXPECT_EQ(values(c, "classification")[0], 2);
    EXPECT_EQ(values(c, "scan_angle")[0], -13);
    EXPECT_EQ(c.field("scan_angle")->type, FieldType::Int8);
    if (c.field("gps_time")) {
      EXPECT_EQ(values(c, "gps_time")[0], 1205902800.0);
    }
    if (c.field("red")) {
      EXPECT_EQ(values(c, "red")[0], 255);
      EXPECT_EQ(values(c, "green")[0], 12);
      EXPECT_EQ(values(c, "blue")[0], 234);
    }
    if (first.empty()) {
      first = c;
    } else {
      EXPECT_LE((c.global(0) - first.global(0)).cwiseAbs().maxCoeff(), 1e-9 * scale);
    }
  }
}

TEST(LasRead, NoPointsFileIsAnEmptyCloudWithItsFourVlrs) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const PointCloud c = readShared(dir, "no-points.las");
  EXPECT_TRUE(c.empty());
  ASSERT_TRUE(c.source.las);
  EXPECT_EQ(c.source.las->vlrs.size(), 4u);
  EXPECT_TRUE(c.source.warnings.empty()) << c.source.warnings.front();
}

TEST(LasRead, EveryOtherSampleMatchesItsHeaderCountAndBounds) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string path = entry.path().string();
    SCOPED_TRACE(path);
    const std::string bytes = readText(path);
    const int minor = bytes[header::kVersionMinor];
    std::uint64_t count = peek<std::uint32_t>(bytes, header::kLegacyCount);
    if (minor >= 4 && peek<std::uint64_t>(bytes, header::kCount14) != 0) count = peek<std::uint64_t>(bytes, header::kCount14);
    const PointCloud c = readLas(path, {});
    EXPECT_EQ(c.size(), count);
    if (c.empty()) continue;
    const Bounds b = c.bounds();
    for (int k = 0; k < 3; ++k) {
      const double scale = peek<double>(bytes, header::kScale + 8 * k);
      const double hmax = peek<double>(bytes, header::kMaxX + 16 * k);
      const double hmin = peek<double>(bytes, header::kMinX + 16 * k);
      // Half a LAS step for the header's rounding, plus the float step of the local coordinate.
      const double tol = 0.5 * scale + std::ldexp(std::max(std::abs(hmin), std::abs(hmax)) + 1.0, -23);
      EXPECT_NEAR(b.min[k], hmin, tol) << "axis " << k;
      EXPECT_NEAR(b.max[k], hmax, tol) << "axis " << k;
    }
  }
}

TEST(LasRead, ExtraBytesFieldsAreNamedAndHoldTheValuesTheyCopy) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const PointCloud c = readShared(dir, "extrabytes.las");
  ASSERT_EQ(c.size(), 1065u);
  // The file's extra bytes copy standard attributes: Colors = RGB (3 x uint16), Flags = return number
  // and number of returns (2 x uint8), Intensity = intensity (uint32), Time = whole GPS seconds
  // (uint64); 7 undocumented "Reserved" bytes sit between them.
  for (const char* n : {"Colors_0", "Colors_1", "Colors_2", "Flags_0", "Flags_1", "Intensity", "Time"})
    ASSERT_TRUE(c.field(n)) << n;
  EXPECT_EQ(c.field("Colors_0")->type, FieldType::UInt16);
  EXPECT_EQ(c.field("Flags_0")->type, FieldType::Int8);  // data type 12: two "char"
  EXPECT_EQ(c.field("Intensity")->type, FieldType::UInt32);
  EXPECT_EQ(c.field("Time")->type, FieldType::UInt64);
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(values(c, "Colors_0")[i], values(c, "red")[i]) << i;
    ASSERT_EQ(values(c, "Colors_1")[i], values(c, "green")[i]) << i;
    ASSERT_EQ(values(c, "Colors_2")[i], values(c, "blue")[i]) << i;
    ASSERT_EQ(values(c, "Flags_0")[i], values(c, "return_number")[i]) << i;
    ASSERT_EQ(values(c, "Flags_1")[i], values(c, "number_of_returns")[i]) << i;
    ASSERT_EQ(values(c, "Intensity")[i], values(c, "intensity")[i]) << i;
    ASSERT_EQ(values(c, "Time")[i], std::floor(values(c, "gps_time")[i])) << i;
  }
  ASSERT_EQ(c.source.warnings.size(), 1u);
  EXPECT_NE(c.source.warnings[0].find("undocumented"), std::string::npos) << c.source.warnings[0];
}

TEST(LasRead, ColouredFileHasSixteenBitRgb) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const PointCloud c = readShared(dir, "1.2-with-color.las");
  ASSERT_EQ(c.size(), 1065u);
  double max_red = 0, max_green = 0, max_blue = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    max_red = std::max(max_red, values(c, "red")[i]);
    max_green = std::max(max_green, values(c, "green")[i]);
    max_blue = std::max(max_blue, values(c, "blue")[i]);
  }
  EXPECT_EQ(c.field("red")->type, FieldType::UInt16);
  EXPECT_GT(max_red, 0);
  EXPECT_GT(max_green, 0);
  EXPECT_GT(max_blue, 0);
  EXPECT_LE(std::max({max_red, max_green, max_blue}), 65535);
}

TEST(LasRead, UtmSizedSampleIsShiftedToARoundNumber) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const PointCloud c = readShared(dir, "sample_c.las");
  ASSERT_EQ(c.size(), 14408u);
  // The automatic shift rounds the first point to 100 m, so local coordinates stay within the site.
  EXPECT_EQ(std::fmod(c.shift.x(), 100.0), 0.0);
  EXPECT_GT(c.shift.x(), 1e5);
  EXPECT_LT(c.points[0].cwiseAbs().maxCoeff(), 100.0f);
  std::set<double> classes(values(c, "classification").begin(), values(c, "classification").end());
  EXPECT_GT(classes.size(), 1u);  // "14,408 classified points"
}

TEST(LasRead, LasToLasKeepsEveryVlrOfAFileWithHundreds) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  const PointCloud c = readShared(dir, "lots_of_vlr.las");
  ASSERT_TRUE(c.source.las);
  ASSERT_EQ(c.source.las->vlrs.size(), 390u);
  TempDir tmp;
  writeBytes(tmp.file("copy.las"), lasBytes(c));
  const PointCloud d = readLas(tmp.file("copy.las"), {});
  ASSERT_EQ(d.source.las->vlrs.size(), 390u);
  for (std::size_t i = 0; i < 390; ++i) {
    EXPECT_EQ(d.source.las->vlrs[i].user_id, c.source.las->vlrs[i].user_id);
    EXPECT_EQ(d.source.las->vlrs[i].record_id, c.source.las->vlrs[i].record_id);
    EXPECT_EQ(d.source.las->vlrs[i].data, c.source.las->vlrs[i].data);
  }
  EXPECT_EQ(d.source.version, "1.1");
  EXPECT_EQ(d.source.las->point_format, 1);
}

TEST(LasRead, EverySampleSurvivesLasToLasExactly) {
  VOLCHANGE_REQUIRE_SHARED(dir, "las");
  TempDir tmp;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(entry.path().string());
    const PointCloud a = readLas(entry.path().string(), {});
    writeBytes(tmp.file("copy.las"), lasBytes(a));
    const PointCloud b = readLas(tmp.file("copy.las"), {});
    // Same scale and offset: the same integers, so the same doubles and the same floats.
    ASSERT_EQ(b.size(), a.size());
    EXPECT_EQ(b.shift, a.shift);
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(b.points[i], a.points[i]) << "point " << i;
    ASSERT_EQ(b.fields.size(), a.fields.size());
    for (const ScalarField& f : a.fields) {
      const ScalarField* g = b.field(f.name);
      ASSERT_TRUE(g) << f.name;
      EXPECT_EQ(g->type, f.type) << f.name;
      EXPECT_EQ(g->values, f.values) << f.name;
    }
    EXPECT_EQ(b.source.version, a.source.version);
    EXPECT_EQ(b.source.las->point_format, a.source.las->point_format);
    EXPECT_EQ(b.source.las->scale, a.source.las->scale);
    EXPECT_EQ(b.source.las->offset, a.source.las->offset);
    EXPECT_EQ(b.source.las->vlrs.size(), a.source.las->vlrs.size());
  }
}
