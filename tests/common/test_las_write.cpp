// LAS writer: write -> read round trips of every point format with every field at generated values,
// the format and version rules for clouds from elsewhere, UTM-sized coordinates, extra bytes, header
// counts, refusals, atomic output and reading speed.

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "test_las_fixtures.h"
#include "test_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <sys/resource.h>

using namespace volchange;
using namespace volchange::test;

namespace {

/// A field of a LAS point format as the specification defines it: name, type, value range.
struct Spec {
  const char* name;
  FieldType type;
  double lo, hi;
};

/// Written from the ASPRS tables, independently of the codec.
std::vector<Spec> fieldsOfFormat(int format) {
  using FT = FieldType;
  const bool ext = format >= 6;
  std::vector<Spec> s = {
      {"intensity", FT::UInt16, 0, 65535},
      {"return_number", FT::UInt8, 0, ext ? 15.0 : 7.0},
      {"number_of_returns", FT::UInt8, 0, ext ? 15.0 : 7.0},
      {"scan_direction_flag", FT::UInt8, 0, 1},
      {"edge_of_flight_line", FT::UInt8, 0, 1},
      {"classification", FT::UInt8, 0, ext ? 255.0 : 31.0},
      {"synthetic", FT::UInt8, 0, 1},
      {"key_point", FT::UInt8, 0, 1},
      {"withheld", FT::UInt8, 0, 1},
      {"user_data", FT::UInt8, 0, 255},
      {"point_source_id", FT::UInt16, 0, 65535},
  };
  if (ext) {
    s.push_back({"overlap", FT::UInt8, 0, 1});
    s.push_back({"scanner_channel", FT::UInt8, 0, 3});
    s.push_back({"scan_angle", FT::Int16, -30000, 30000});
  } else {
    s.push_back({"scan_angle", FT::Int8, -90, 90});
  }
  if (format != 0 && format != 2) s.push_back({"gps_time", FT::Float64, 0, 1e9});
  if (format == 2 || format == 3 || format == 5 || format == 7 || format == 8 || format == 10) {
    s.push_back({"red", FT::UInt16, 0, 65535});
    s.push_back({"green", FT::UInt16, 0, 65535});
    s.push_back({"blue", FT::UInt16, 0, 65535});
  }
  if (format == 8 || format == 10) s.push_back({"nir", FT::UInt16, 0, 65535});
  if (format == 4 || format == 5 || format == 9 || format == 10) {
    s.push_back({"wave_packet_descriptor_index", FT::UInt8, 0, 255});
    s.push_back({"waveform_data_offset", FT::UInt64, 0, 1e15});
    s.push_back({"waveform_packet_size", FT::UInt32, 0, 4294967295.0});
    s.push_back({"return_point_waveform_location", FT::Float32, -1e4, 1e4});
    s.push_back({"waveform_xt", FT::Float32, -1, 1});
    s.push_back({"waveform_yt", FT::Float32, -1, 1});
    s.push_back({"waveform_zt", FT::Float32, -1, 1});
  }
  return s;
}

/// A cloud with every field of \p format at random values over the whole range, as if read from LAS
/// 1.minor format \p format.
PointCloud fullCloud(int format, int minor, std::size_t n, std::uint32_t seed) {
  PointCloud c = boxCloud(n, {1000.0, 2000.0, 100.0});
  std::mt19937 rng(seed);
  for (const Spec& s : fieldsOfFormat(format)) {
    ScalarField& f = c.addField(s.name, s.type);
    std::uniform_real_distribution<double> u(s.lo, s.hi);
    for (double& v : f.values) {
      const double x = u(rng);
      if (s.type == FieldType::Float32) v = static_cast<float>(x);
      else if (s.type == FieldType::Float64) v = x;
      else v = std::round(x);
    }
  }
  auto layout = std::make_shared<LasLayout>();
  layout->version_minor = static_cast<std::uint8_t>(minor);
  layout->point_format = static_cast<std::uint8_t>(format);
  layout->scale = Eigen::Vector3d::Constant(0.001);
  layout->offset = {1000.0, 2000.0, 0.0};
  c.source.las = layout;
  return c;
}

PointCloud roundTrip(const PointCloud& c, const TempDir& dir, const WriteOptions& options = {}) {
  writeBytes(dir.file("rt.las"), lasBytes(c, options));
  return readLas(dir.file("rt.las"), {});
}

void expectSameFields(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const ScalarField& f : a.fields) {
    SCOPED_TRACE(f.name);
    const ScalarField* g = b.field(f.name);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->type, f.type);
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(g->values[i], f.values[i]) << "point " << i;
  }
}

}  // namespace

TEST(LasWrite, EveryFormatRoundTripsEveryFieldInEveryVersionThatHasIt) {
  TempDir dir;
  for (int format = 0; format <= 10; ++format) {
    std::vector<int> minors = format <= 1   ? std::vector<int>{0, 1, 2, 3, 4}
                              : format <= 3 ? std::vector<int>{2, 3, 4}
                              : format <= 5 ? std::vector<int>{3, 4}
                                            : std::vector<int>{4};
    for (int minor : minors) {
      SCOPED_TRACE("format " + std::to_string(format) + ", LAS 1." + std::to_string(minor));
      const PointCloud c = fullCloud(format, minor, 300, 17u + static_cast<std::uint32_t>(format));
      const PointCloud d = roundTrip(c, dir);
      EXPECT_EQ(d.source.version, "1." + std::to_string(minor));
      ASSERT_TRUE(d.source.las);
      EXPECT_EQ(d.source.las->point_format, format);
      EXPECT_TRUE(d.source.warnings.empty()) << d.source.warnings.front();
      EXPECT_EQ(d.fields.size(), c.fields.size());  // no extra bytes: every field had its slot
      expectSameFields(c, d);
      for (std::size_t i = 0; i < c.size(); ++i)
        ASSERT_LT((d.global(i) - c.global(i)).cwiseAbs().maxCoeff(), 0.5e-3 + 1e-9) << i;
      // Header counts, from the bytes.
      const std::string bytes = readText(dir.file("rt.las"));
      const auto& rn = c.field("return_number")->values;
      for (int r = 1; r <= 15; ++r) {
        const auto expected = static_cast<std::uint64_t>(std::count(rn.begin(), rn.end(), r));
        if (minor >= 4) {
          EXPECT_EQ(peek<std::uint64_t>(bytes, header::kByReturn14 + 8 * (r - 1)), expected) << r;
        }
        if (r <= 5) {
          EXPECT_EQ(peek<std::uint32_t>(bytes, header::kLegacyByReturn + 4 * (r - 1)), format < 6 ? expected : 0) << r;
        }
      }
      EXPECT_EQ(peek<std::uint32_t>(bytes, header::kLegacyCount), format < 6 ? 300u : 0u);
      if (minor >= 4) {
        EXPECT_EQ(peek<std::uint64_t>(bytes, header::kCount14), 300u);
      }
    }
  }
}

TEST(LasWrite, HeaderBoundsAreTheBoundsOfTheStoredCoordinates) {
  TempDir dir;
  PointCloud c = boxCloud(1000, {350000.0, 5600000.0, 20.0});
  const PointCloud d = roundTrip(c, dir);
  const std::string bytes = readText(dir.file("rt.las"));
  const Bounds b = c.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(peek<double>(bytes, header::kMinX + 16 * k), b.min[k], 0.5e-4);
    EXPECT_NEAR(peek<double>(bytes, header::kMaxX + 16 * k), b.max[k], 0.5e-4);
  }
  EXPECT_TRUE(d.source.warnings.empty());
}

TEST(LasWrite, CloudsFromElsewhereGetTheDocumentedFormatAndVersion) {
  TempDir dir;
  struct Case {
    std::vector<std::pair<const char*, FieldType>> fields;
    int format;
    const char* version;
  };
  const std::vector<Case> cases = {
      {{}, 0, "1.2"},
      {{{"gps_time", FieldType::Float64}}, 1, "1.2"},
      {{{"red", FieldType::UInt8}, {"green", FieldType::UInt8}, {"blue", FieldType::UInt8}}, 2, "1.2"},
      {{{"gps_time", FieldType::Float64}, {"red", FieldType::UInt16}, {"green", FieldType::UInt16}, {"blue", FieldType::UInt16}}, 3, "1.2"},
      {{{"overlap", FieldType::UInt8}}, 6, "1.4"},
      {{{"red", FieldType::UInt16}, {"green", FieldType::UInt16}, {"blue", FieldType::UInt16}, {"scanner_channel", FieldType::UInt8}}, 7, "1.4"},
      {{{"nir", FieldType::UInt16}}, 8, "1.4"},
      {{{"scalar_change_score", FieldType::Float32}}, 0, "1.4"},
  };
  for (const Case& k : cases) {
    PointCloud c = boxCloud(10);
    for (const auto& [name, type] : k.fields) c.addField(name, type).values.assign(c.size(), 1.0);
    const PointCloud d = roundTrip(c, dir);
    SCOPED_TRACE(k.format);
    EXPECT_EQ(d.source.las->point_format, k.format);
    EXPECT_EQ(d.source.version, k.version);
    for (const auto& [name, type] : k.fields) EXPECT_TRUE(d.field(name)) << name;
  }
  // A class above 31 needs the 1.4 formats.
  PointCloud c = boxCloud(3);
  c.addField("classification", FieldType::UInt8).values = {2, 40, 6};
  const PointCloud d = roundTrip(c, dir);
  EXPECT_EQ(d.source.las->point_format, 6);
  EXPECT_EQ(d.field("classification")->values, c.field("classification")->values);
}

TEST(LasWrite, EightBitColoursBecomeSixteenBit) {
  TempDir dir;
  PointCloud c = boxCloud(3);
  c.addField("red", FieldType::UInt8).values = {0, 128, 255};
  c.addField("green", FieldType::UInt8).values = {1, 2, 3};
  c.addField("blue", FieldType::UInt16).values = {0, 1000, 65535};
  const PointCloud d = roundTrip(c, dir);
  EXPECT_EQ(d.field("red")->values, (std::vector<double>{0, 128 * 257, 65535}));
  EXPECT_EQ(d.field("green")->values, (std::vector<double>{257, 514, 771}));
  EXPECT_EQ(d.field("blue")->values, (std::vector<double>{0, 1000, 65535}));
  EXPECT_EQ(d.field("red")->type, FieldType::UInt16);
}

TEST(LasWrite, UtmCoordinatesKeepEveryPointWithinTheScale) {
  TempDir dir;
  // The truth in double; the cloud holds it as floats about a shift, as every reader makes it.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  std::vector<Eigen::Vector3d> truth;
  PointCloud c;
  c.shift = {512300.0, 5403200.0, 200.0};
  for (int i = 0; i < 5000; ++i) {
    truth.emplace_back(512345.678 + u(rng), 5403210.123 + u(rng), 234.5 + u(rng) / 10);
    c.points.push_back((truth.back() - c.shift).cast<float>());
  }
  for (const double scale : {1e-4, 1e-3}) {
    WriteOptions opt;
    opt.las_scale = scale;
    const PointCloud d = roundTrip(c, dir, opt);
    EXPECT_EQ(d.source.las->offset, c.shift);  // the shift is the round number near the data
    EXPECT_EQ(d.shift, ShiftPolicy::automatic().shiftFor(truth[0]));
    double worst = 0;
    for (std::size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, (d.global(i) - truth[i]).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, scale) << "scale " << scale;
  }
}

TEST(LasWrite, ExtraFieldsSurviveWithTheirNameAndType) {
  TempDir dir;
  PointCloud c = boxCloud(200);
  ScalarField& score = c.addField("scalar_change_score", FieldType::Float32);
  ScalarField& label = c.addField("component", FieldType::Int32);
  ScalarField& dist = c.addField("distance", FieldType::Float64);
  for (std::size_t i = 0; i < c.size(); ++i) {
    score.values[i] = static_cast<float>(std::sin(0.1 * i) * 3.7);
    label.values[i] = static_cast<double>(i) * 1000.0 - 7e4;
    dist.values[i] = std::sqrt(static_cast<double>(i)) * 1e-7;
  }
  score.values[7] = std::nan("");  // a float keeps its NaN
  PointCloud d = roundTrip(c, dir);
  EXPECT_EQ(d.source.version, "1.4");
  ScalarField* s = d.field("scalar_change_score");
  ASSERT_TRUE(s);
  EXPECT_TRUE(std::isnan(s->values[7]));
  c.field("scalar_change_score")->values[7] = 0;  // NaN != NaN: compare the rest exactly
  s->values[7] = 0;
  expectSameFields(c, d);
  EXPECT_EQ(d.source.las->extra_bytes.size(), 3u);

  // LAS -> LAS again: the extra-bytes VLR is regenerated, not duplicated.
  const PointCloud e = roundTrip(d, dir);
  expectSameFields(d, e);
  int extra_vlrs = 0;
  for (const LasVlr& v : e.source.las->vlrs) extra_vlrs += v.user_id == "LASF_Spec" && v.record_id == 4;
  EXPECT_EQ(extra_vlrs, 1);
}

TEST(LasWrite, ScaledExtraBytesAreWrittenBackWithTheirOwnScale) {
  TempDir dir;
  PointCloud c = boxCloud(50);
  c.addField("height", FieldType::Float64);
  for (std::size_t i = 0; i < c.size(); ++i) c.field("height")->values[i] = 0.01 * static_cast<double>(i) - 0.2;
  auto layout = std::make_shared<LasLayout>();
  LasExtraBytes eb;
  eb.name = "height";
  eb.data_type = 4;  // int16 in centimetres
  eb.has_scale = true;
  eb.scale = 0.01;
  layout->extra_bytes.push_back(eb);
  c.source.las = layout;
  const PointCloud d = roundTrip(c, dir);
  ASSERT_EQ(d.source.las->extra_bytes.size(), 1u);
  EXPECT_EQ(d.source.las->extra_bytes[0].data_type, 4);
  EXPECT_EQ(d.source.las->extra_bytes[0].scale, 0.01);
  EXPECT_EQ(readText(dir.file("rt.las")).size(), 227 + 54 + 192 + 50 * (20 + 2));
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_NEAR(d.field("height")->values[i], c.field("height")->values[i], 1e-12);
}

TEST(LasWrite, SourceFormatIsPromotedWhenFieldsAreAdded) {
  TempDir dir;
  PointCloud c = fullCloud(1, 2, 20, 3);
  c.addField("red", FieldType::UInt16);
  c.addField("green", FieldType::UInt16);
  c.addField("blue", FieldType::UInt16);
  PointCloud d = roundTrip(c, dir);
  EXPECT_EQ(d.source.las->point_format, 3);
  EXPECT_EQ(d.source.version, "1.2");
  c.addField("nir", FieldType::UInt16);
  d = roundTrip(c, dir);
  EXPECT_EQ(d.source.las->point_format, 8);
  EXPECT_EQ(d.source.version, "1.4");
  // The legacy rank (int8, degrees) became the 1.4 angle (int16, 0.006 degree steps).
  for (std::size_t i = 0; i < c.size(); ++i)
    EXPECT_NEAR(d.field("scan_angle")->values[i] * 0.006, c.field("scan_angle")->values[i], 0.003);
}

TEST(LasWrite, OffsetMovesOnlyWhenTheCoordinatesNoLongerFit) {
  TempDir dir;
  PointCloud c = fullCloud(0, 2, 10, 1);
  PointCloud d = roundTrip(c, dir);
  EXPECT_EQ(d.source.las->offset, c.source.las->offset);
  // 3000 km away at 1 mm: beyond int32 from the old offset; a round offset near the data is chosen.
  c.shift += Eigen::Vector3d(3.0e6, 0.0, 0.0);
  d = roundTrip(c, dir);
  EXPECT_NE(d.source.las->offset.x(), c.source.las->offset.x());
  EXPECT_EQ(std::fmod(d.source.las->offset.x(), 1000.0), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) EXPECT_LT((d.global(i) - c.global(i)).cwiseAbs().maxCoeff(), 0.5e-3 + 1e-6);
}

TEST(LasWrite, ValuesOutsideTheirSlotAreRefused) {
  PointCloud c = fullCloud(3, 2, 5, 1);
  c.field("classification")->values[2] = 40;  // format 3 holds classes 0-31
  try {
    lasBytes(c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("field 'classification' of point 2 is 40"), std::string::npos) << e.what();
  }
  PointCloud n = boxCloud(3);
  n.points[1].y() = std::nanf("");
  EXPECT_THROW(lasBytes(n), Error);
  PointCloud l = boxCloud(3);
  l.addField(std::string(40, 'x'), FieldType::Float32);
  EXPECT_THROW(lasBytes(l), Error);
}

TEST(LasWrite, CoordinatesBeyondInt32AreRefusedAndLeaveNoFile) {
  TempDir dir;
  PointCloud c = boxCloud(2);
  c.points[1].x() = 500000.0f;  // 500 km at 0.1 mm: 5e9 steps
  const std::string path = dir.file("out.las");
  try {
    writeFileAtomically(path, [&](std::ostream& out) { writeLas(out, c, {}); });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than int32 holds"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // neither the output nor its temporary file
  WriteOptions coarse;
  coarse.las_scale = 1e-3;
  writeFileAtomically(path, [&](std::ostream& out) { writeLas(out, c, coarse); });
  EXPECT_NEAR(readLas(path, {}).global(1).x(), 500000.0, 1e-3);
}

TEST(LasWrite, ExtendedVlrsOfLas14AreKeptAfterThePoints) {
  TempDir dir;
  PointCloud c = fullCloud(6, 4, 10, 2);
  auto layout = std::make_shared<LasLayout>(*c.source.las);
  layout->vlrs.push_back({"LASF_Projection", 2112, "WKT", std::vector<std::uint8_t>(30, 'w'), false});
  layout->vlrs.push_back({"big", 1, "more than 64 KiB", std::vector<std::uint8_t>(70000, 3), true});
  c.source.las = layout;
  const PointCloud d = roundTrip(c, dir);
  ASSERT_EQ(d.source.las->vlrs.size(), 2u);
  EXPECT_FALSE(d.source.las->vlrs[0].extended);
  EXPECT_TRUE(d.source.las->vlrs[1].extended);
  EXPECT_EQ(d.source.las->vlrs[1].data, layout->vlrs[1].data);
  EXPECT_TRUE(d.source.warnings.empty());
  expectSameFields(c, d);
}

TEST(LasWrite, AllDefaultCoreAttributesAreLeftOutAndWrittenBackAlike) {
  TempDir dir;
  PointCloud c = boxCloud(100);
  c.addField("intensity", FieldType::UInt16).values.assign(100, 7.0);
  c.addField("gps_time", FieldType::Float64);  // all zero, but format 1's own attribute: kept
  const PointCloud d = roundTrip(c, dir);
  const std::string first = readText(dir.file("rt.las"));
  std::vector<std::string> names;
  for (const ScalarField& f : d.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"intensity", "gps_time"}));
  // Written again from what was read: the same points, byte for byte (the header's date may differ).
  roundTrip(d, dir);
  const std::string second = readText(dir.file("rt.las"));
  ASSERT_EQ(second.size(), first.size());
  EXPECT_EQ(second.substr(227), first.substr(227));
  EXPECT_EQ(peek<std::uint32_t>(second, header::kLegacyByReturn), 100u);  // all single returns
}

TEST(LasWrite, Las13WaveformRecordIsKeptAfterThePoints) {
  TempDir dir;
  PointCloud c = fullCloud(4, 3, 10, 4);
  auto layout = std::make_shared<LasLayout>(*c.source.las);
  layout->vlrs.push_back({"LASF_Spec", 100, "waveform packet descriptor", std::vector<std::uint8_t>(26, 9), false});
  layout->vlrs.push_back({"LASF_Spec", 65535, "waveform data", std::vector<std::uint8_t>(1000, 5), true});
  c.source.las = layout;
  const PointCloud d = roundTrip(c, dir);
  ASSERT_EQ(d.source.las->vlrs.size(), 2u);
  EXPECT_EQ(d.source.las->vlrs[1].data, layout->vlrs[1].data);
  const std::string bytes = readText(dir.file("rt.las"));
  const std::uint64_t points_end = peek<std::uint32_t>(bytes, header::kOffsetToPoints) + 10 * 57;
  EXPECT_EQ(peek<std::uint64_t>(bytes, 227), points_end);  // start of the waveform data record
  EXPECT_EQ(peek<std::uint16_t>(bytes, 6) & 2, 2);          // global encoding: waveform data internal
  expectSameFields(c, d);
  // Written as format 1 the waveform fields have no slot: the descriptors and data are dropped.
  PointCloud e = d;
  auto as1 = std::make_shared<LasLayout>(*d.source.las);
  as1->point_format = 1;
  e.source.las = as1;
  for (const char* n : {"wave_packet_descriptor_index", "waveform_data_offset", "waveform_packet_size",
                        "return_point_waveform_location", "waveform_xt", "waveform_yt", "waveform_zt"})
    e.fields.erase(std::find_if(e.fields.begin(), e.fields.end(), [&](const ScalarField& f) { return f.name == n; }));
  const PointCloud f = roundTrip(e, dir);
  EXPECT_TRUE(f.source.las->vlrs.empty());
  EXPECT_EQ(f.source.las->point_format, 1);
}

TEST(LasCloudIo, ReadCloudAndWriteCloudGoThroughTheLasCodec) {
  TempDir dir;
  PointCloud c = fullCloud(7, 4, 50, 8);
  writeCloud(dir.file("a.las"), c);
  const PointCloud d = readCloud(dir.file("a.las"));
  EXPECT_EQ(d.source.format, "las");
  EXPECT_EQ(d.source.las->point_format, 7);
  expectSameFields(c, d);
  // A .laz name with LAS bytes inside is read as what its header says: uncompressed LAS.
  std::filesystem::copy_file(dir.file("a.las"), dir.file("a.laz"));
  EXPECT_EQ(readCloud(dir.file("a.laz")).source.format, "las");
}

TEST(LasCloudIo, FailedWriteCloudLeavesNoFileBehind) {
  TempDir dir;
  PointCloud c = boxCloud(2);
  c.points[1].x() = 500000.0f;  // 5e9 steps of 0.1 mm
  EXPECT_THROW(writeCloud(dir.file("out.las"), c), Error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// Timed in CPU seconds (user + system, page faults included): on the shared 2-core machine wall time
// measures the scheduler as much as the reader. Every field of format 3 varies here, the worst case:
// all 16 are materialised.
TEST(LasReadSpeed, HalfAMillionPointsReadWellUnderAThirdOfASecond) {
  TempDir dir;
  PointCloud c = fullCloud(3, 2, 500000, 9);
  writeBytes(dir.file("big.las"), lasBytes(c));
  c = PointCloud();
  const auto cpuSeconds = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  };
  double best_cpu = 1e9, best_wall = 1e9;
  for (int run = 0; run < 3; ++run) {
    const double cpu0 = cpuSeconds();
    const auto start = std::chrono::steady_clock::now();
    const PointCloud d = readLas(dir.file("big.las"), {});
    best_wall = std::min(best_wall, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    best_cpu = std::min(best_cpu, cpuSeconds() - cpu0);
    ASSERT_EQ(d.size(), 500000u);
    ASSERT_EQ(d.fields.size(), 16u);
  }
  std::cout << "[ LAS     ] 500,000 points of format 3 (16 fields) read in " << best_cpu * 1e3 << " ms CPU, "
            << best_wall * 1e3 << " ms wall (best of 3)\n";
  EXPECT_LT(best_cpu, 0.3);
}
