#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/ply_io.h>

#include "test_cloud_io_support.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

using namespace volchange;
using volchange::test::TempDir;

namespace {

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

template <typename T>
void put(std::string& s, T v, bool big_endian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

/// Runs \p f, expecting a FileError naming \p path whose location contains \p where and whose text
/// contains \p what.
template <typename F>
void expectFileError(F f, const std::string& path, const std::string& where, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one at '" << where << "' about '" << what << "'";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(e.where().find(where), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

ReadOptions withShift(const Eigen::Vector3d& shift) {
  ReadOptions o;
  o.shift = ShiftPolicy::fixed(shift);
  return o;
}

/// A cloud with one field of every PLY type, values at the ends of each type's range.
PointCloud everyTypeCloud(bool utm) {
  PointCloud c = test::makeSurveyCloud(200, utm, 11);
  c.fields.clear();
  const std::pair<const char*, FieldType> types[] = {
      {"f_int8", FieldType::Int8},     {"f_uint8", FieldType::UInt8},     {"f_int16", FieldType::Int16},
      {"f_uint16", FieldType::UInt16}, {"f_int32", FieldType::Int32},     {"f_uint32", FieldType::UInt32},
      {"f_float32", FieldType::Float32}, {"f_float64", FieldType::Float64}};
  const double lo[] = {-128, 0, -32768, 0, -2147483648.0, 0, -3.25e38, -1.0e300};
  const double hi[] = {127, 255, 32767, 65535, 2147483647.0, 4294967295.0, 0.1f, 1.0 / 3.0};
  for (std::size_t t = 0; t < 8; ++t) {
    ScalarField& f = c.addField(types[t].first, types[t].second);
    for (std::size_t i = 0; i < c.size(); ++i) f.values[i] = i % 3 == 0 ? lo[t] : i % 3 == 1 ? hi[t] : double(i % 100);
  }
  return c;
}

}  // namespace

struct PlyCase {
  WriteOptions::PlyEncoding encoding;
  bool utm;  // shifted, so x/y/z go out as double
};

class PlyRoundTrip : public ::testing::TestWithParam<PlyCase> {};

TEST_P(PlyRoundTrip, KeepsCoordinatesAndEveryFieldWithItsType) {
  TempDir dir;
  const std::string path = dir.file("cloud.ply");
  const PointCloud original = everyTypeCloud(GetParam().utm);
  WriteOptions w;
  w.ply_encoding = GetParam().encoding;
  writeCloud(path, original, w);
  const PointCloud back = readCloud(path, withShift(original.shift));

  ASSERT_EQ(back.size(), original.size());
  EXPECT_EQ(back.source.format, "ply");
  EXPECT_EQ(back.source.double_coordinates, GetParam().utm);
  const bool ascii = GetParam().encoding == WriteOptions::PlyEncoding::Ascii;
  if (ascii) {
    EXPECT_LT(test::maxGlobalError(original, back), 1e-5);
  } else {
    for (std::size_t i = 0; i < original.size(); ++i) ASSERT_EQ(back.points[i], original.points[i]) << "point " << i;
  }
  ASSERT_EQ(back.fields.size(), original.fields.size());
  for (std::size_t f = 0; f < original.fields.size(); ++f) {
    EXPECT_EQ(back.fields[f].name, original.fields[f].name);
    EXPECT_EQ(back.fields[f].type, original.fields[f].type) << original.fields[f].name;
    for (std::size_t i = 0; i < original.size(); ++i) {
      const double expected = original.fields[f].type == FieldType::Float32
                                  ? static_cast<double>(static_cast<float>(original.fields[f].values[i]))
                                  : original.fields[f].values[i];
      ASSERT_EQ(back.fields[f].values[i], expected) << original.fields[f].name << " point " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    EncodingsAndCoordinateTypes, PlyRoundTrip,
    ::testing::Values(PlyCase{WriteOptions::PlyEncoding::BinaryLittleEndian, false},
                      PlyCase{WriteOptions::PlyEncoding::BinaryLittleEndian, true},
                      PlyCase{WriteOptions::PlyEncoding::BinaryBigEndian, false},
                      PlyCase{WriteOptions::PlyEncoding::BinaryBigEndian, true},
                      PlyCase{WriteOptions::PlyEncoding::Ascii, false}, PlyCase{WriteOptions::PlyEncoding::Ascii, true}),
    [](const ::testing::TestParamInfo<PlyCase>& info) {
      const char* e = info.param.encoding == WriteOptions::PlyEncoding::Ascii            ? "Ascii"
                      : info.param.encoding == WriteOptions::PlyEncoding::BinaryBigEndian ? "BigEndian"
                                                                                          : "LittleEndian";
      return std::string(e) + (info.param.utm ? "DoubleUtm" : "FloatLocal");
    });

TEST(PlyWrite, GlobalCoordinatesGoOutAsDoubleAndReadBackToTheMillimetreWithAnyShift) {
  TempDir dir;
  const std::string path = dir.file("utm.ply");
  const PointCloud original = test::makeSurveyCloud(1000, true);
  writeCloud(path, original);
  const std::string head = test::readText(path).substr(0, 300);
  EXPECT_NE(head.find("property double x"), std::string::npos) << head;
  EXPECT_EQ(head.find("comment volchange shift"), std::string::npos) << "coordinates are written global";
  const PointCloud automatic = readCloud(path);
  EXPECT_EQ(automatic.shift, ShiftPolicy::automatic().shiftFor(original.global(0)));
  EXPECT_LT(test::maxGlobalError(original, automatic), 1e-3);
  const PointCloud other = readCloud(path, withShift({512000.0, 5412000.0, 0.0}));
  EXPECT_LT(test::maxGlobalError(original, other), 1e-3);
}

TEST(PlyWrite, SixtyFourBitIntegersGoOutAsDoubleBecauseThePlySpecHasNoSuchType) {
  TempDir dir;
  PointCloud c = test::makeSurveyCloud(10, false);
  c.fields.clear();
  ScalarField& f = c.addField("id", FieldType::UInt64);
  for (std::size_t i = 0; i < c.size(); ++i) f.values[i] = 9007199254740993.0 - 2.0 * static_cast<double>(i);  // > 2^53
  writeCloud(dir.file("id.ply"), c);
  EXPECT_NE(test::readText(dir.file("id.ply")).find("property double id"), std::string::npos);
  const PointCloud back = readCloud(dir.file("id.ply"));
  ASSERT_NE(back.field("id"), nullptr);
  EXPECT_EQ(back.field("id")->values, f.values);
}

TEST(PlyRead, SkipsFacesAndOtherElementsBeforeAndAfterTheVerticesInEveryEncoding) {
  TempDir dir;
  for (int encoding = 0; encoding < 3; ++encoding) {
    const bool big = encoding == 2;
    std::string header = std::string("ply\nformat ") +
                         (encoding == 0 ? "ascii" : big ? "binary_big_endian" : "binary_little_endian") +
                         " 1.0\ncomment made by hand\nobj_info scanner 42\n"
                         "element face 3\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
                         "element edge 2\nproperty int vertex1\nproperty int vertex2\n"
                         "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
                         "element material 1\nproperty list int float values\n"
                         "end_header\n";
    const float xyz[4][3] = {{1, 2, 3}, {-4.5f, 5.25f, 6}, {7, 8, -9}, {0.125f, 0, 1e3f}};
    std::string body;
    if (encoding == 0) {
      body = "3 0 1 2 9\n4 0 1 2 3 8\n0 7\n0 1\n2 3\n";
      for (int v = 0; v < 4; ++v)
        body += std::to_string(xyz[v][0]) + " " + std::to_string(xyz[v][1]) + " " + std::to_string(xyz[v][2]) + " " +
                std::to_string(10 * v) + "\n";
      body += "3 1.5 2.5 3.5\n";
    } else {
      const int lens[3] = {3, 4, 0};
      for (int f = 0; f < 3; ++f) {
        put<std::uint8_t>(body, static_cast<std::uint8_t>(lens[f]));
        for (int k = 0; k < lens[f]; ++k) put<std::int32_t>(body, k, big);
        put<std::uint8_t>(body, 9);
      }
      for (int e = 0; e < 4; ++e) put<std::int32_t>(body, e, big);
      for (int v = 0; v < 4; ++v) {
        for (int k = 0; k < 3; ++k) put<float>(body, xyz[v][k], big);
        put<std::uint8_t>(body, static_cast<std::uint8_t>(10 * v));
      }
      put<std::int32_t>(body, 2, big);
      put<float>(body, 1.5f, big);
      put<float>(body, 2.5f, big);
    }
    const std::string path = dir.file("mesh" + std::to_string(encoding) + ".ply");
    writeBytes(path, header + body);
    const PointCloud c = readCloud(path);
    ASSERT_EQ(c.size(), 4u) << "encoding " << encoding;
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(c.points[v][k], xyz[v][k]) << "encoding " << encoding;
    ASSERT_EQ(c.fields.size(), 1u);
    EXPECT_EQ(c.fields[0].name, "red");
    EXPECT_EQ(c.fields[0].type, FieldType::UInt8);
    EXPECT_EQ(c.fields[0].values, (std::vector<double>{0, 10, 20, 30}));
    EXPECT_TRUE(std::any_of(c.source.warnings.begin(), c.source.warnings.end(),
                            [](const std::string& w) { return w.find("'face'") != std::string::npos; }));
  }
}

TEST(PlyRead, AcceptsCrlfLineEndsAndTheSizedTypeNames) {
  TempDir dir;
  const std::string path = dir.file("crlf.ply");
  writeBytes(path,
             "ply\r\nformat ascii 1.0\r\ncomment CRLF\r\nelement vertex 2\r\nproperty float64 x\r\nproperty float32 y\r\n"
             "property int32 z\r\nproperty uint8 scalar_Classification\r\nproperty int16 scal\r\nend_header\r\n"
             "512345.678 2.5 -3 7 -12\r\n+1e2 -0.5 4 255 32767\r\n");
  const PointCloud c = readCloud(path, withShift(Eigen::Vector3d::Zero()));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c.source.double_coordinates);
  EXPECT_NEAR(c.global(0).x(), 512345.678, 0.05);  // float without shift, as asked
  EXPECT_DOUBLE_EQ(c.global(1).x(), 100.0);
  ASSERT_NE(c.field("scalar_Classification"), nullptr);
  EXPECT_EQ(c.field("scalar_Classification")->type, FieldType::UInt8);
  EXPECT_EQ(c.field("scalar_Classification")->values, (std::vector<double>{7, 255}));
  EXPECT_EQ(c.field("scal")->type, FieldType::Int16);
  EXPECT_EQ(c.field("scal")->values, (std::vector<double>{-12, 32767}));
}

TEST(PlyRead, ShiftsFromTheFirstValidPointAndSkipsNanPointsWithACount) {
  TempDir dir;
  const std::string path = dir.file("nan.ply");
  writeBytes(path,
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
             "property float q\nend_header\n"
             "nan 5412345.5 100 1\n512345.25 5412345.5 inf 2\n512345.25 5412345.5 210.75 3\n512346.5 5412340 211 4\n");
  const PointCloud c = readCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.shift, Eigen::Vector3d(512300.0, 5412300.0, 200.0));
  EXPECT_NEAR(c.global(0).z(), 210.75, 1e-6);
  EXPECT_EQ(c.field("q")->values, (std::vector<double>{3, 4}));
  ASSERT_EQ(c.source.warnings.size(), 1u);
  EXPECT_NE(c.source.warnings[0].find("skipped 2 points"), std::string::npos) << c.source.warnings[0];
  EXPECT_NE(c.source.warnings[0].find("vertex 0"), std::string::npos) << c.source.warnings[0];

  ReadOptions strict;
  strict.skip_invalid_points = false;
  expectFileError([&] { readPly(path, strict); }, path, "vertex 0", "NaN");
}

TEST(PlyRead, BadFilesGiveAFileErrorNamingTheFileAndThePlace) {
  TempDir dir;
  const std::string p = dir.file("bad.ply");
  const std::string xyz_header = "element vertex 2\nproperty float x\nproperty float y\nproperty float z\n";

  writeBytes(p, "ply\nformat ascii 1.0\n" + xyz_header + "1 2 3\n4 5 6\n");
  expectFileError([&] { readCloud(p); }, p, "header", "end_header");

  writeBytes(p, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n");
  expectFileError([&] { readCloud(p); }, p, "header line 4", "float128");

  writeBytes(p, "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n"
                "property float z\nend_header\n1 1 2 3\n");
  expectFileError([&] { readCloud(p); }, p, "header", "list");

  writeBytes(p, "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nend_header\n" +
                    std::string(16, '\0'));
  expectFileError([&] { readCloud(p); }, p, "header", "x, y or z");

  writeBytes(p, "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0\n");
  expectFileError([&] { readCloud(p); }, p, "header", "no 'element vertex'");

  writeBytes(p, "ply\nformat binary_middle_endian 1.0\n" + xyz_header + "end_header\n");
  expectFileError([&] { readCloud(p); }, p, "header line 2", "binary_middle_endian");

  // A count that the file cannot hold is refused before anything is allocated for it.
  writeBytes(p, "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000000\nproperty double x\n"
                "property double y\nproperty double z\nend_header\n" + std::string(48, '\0'));
  expectFileError([&] { readCloud(p); }, p, "header", "4000000000000");

  // Truncated: the header promises two vertices, the data holds one and a half.
  writeBytes(p, "ply\nformat binary_little_endian 1.0\n" + xyz_header + "end_header\n" + std::string(18, '\0'));
  expectFileError([&] { readCloud(p); }, p, "header", "truncated");

  // A face list longer than what follows (binary lists are read, then skipped).
  std::string cut = "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uchar int vertex_indices\n" +
                    xyz_header + "end_header\n";
  put<std::uint8_t>(cut, 200);
  cut += std::string(30, '\1');
  writeBytes(p, cut);
  expectFileError([&] { readCloud(p); }, p, "face 0", "ends early");

  writeBytes(p, "ply\nformat ascii 1.0\n" + xyz_header + "end_header\n1 2 3\n4 five 6\n");
  expectFileError([&] { readCloud(p); }, p, "line 9", "'five' is not a number");

  writeBytes(p, "ply\nformat ascii 1.0\n" + xyz_header + "end_header\n1 2 3\n4.0 5.0\n");
  expectFileError([&] { readCloud(p); }, p, "line 9", "expected 3 values, found 2");

  writeBytes(p, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                "end_header\n1.000 2.000 3.000\n4.000 5.000 6.000\n");
  expectFileError([&] { readCloud(p); }, p, "vertex 2", "ends early");

  writeBytes(p, "ply\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n");
  expectFileError([&] { readCloud(p); }, p, "header", "format");
}

TEST(PlyPerformance, HalfAMillionDoublePointsReadAndWriteInWellUnderAThirdOfASecond) {
  TempDir dir;
  const std::string path = dir.file("big.ply");
  const PointCloud cloud = test::makeSurveyCloud(500000, true);
  const double write_s = test::bestSeconds(3, [&] { writeCloud(path, cloud); });
  PointCloud back;
  const double read_s = test::bestSeconds(3, [&] { back = readCloud(path, withShift(cloud.shift)); });
  std::printf("[ measured ] 500,000 points, double x/y/z + 4 fields: write %.3f s, read %.3f s\n", write_s, read_s);
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(back.points.back(), cloud.points.back());
  EXPECT_LT(write_s, 0.3);
  EXPECT_LT(read_s, 0.3);
}

TEST(PlyRead, EveryTruncationAndEveryCorruptedHeaderByteIsAFileErrorOrAReadNeverACrash) {
  TempDir dir;
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement face 2\nproperty list uchar int vertex_indices\n"
                    "element vertex 3\nproperty double x\nproperty double y\nproperty double z\nproperty ushort i\n"
                    "end_header\n";
  const std::size_t header_size = ply.size();
  for (int f = 0; f < 2; ++f) {
    put<std::uint8_t>(ply, 3);
    for (int k = 0; k < 3; ++k) put<std::int32_t>(ply, k);
  }
  for (int v = 0; v < 3; ++v) {
    for (int k = 0; k < 3; ++k) put<double>(ply, 512300.0 + v + 0.25 * k);
    put<std::uint16_t>(ply, static_cast<std::uint16_t>(v));
  }
  const std::string path = dir.file("t.ply");
  writeBytes(path, ply);
  ASSERT_EQ(readCloud(path).size(), 3u);
  for (std::size_t n = 0; n < ply.size(); ++n) {
    writeBytes(path, ply.substr(0, n));
    EXPECT_THROW(readPly(path, {}), FileError) << "truncated to " << n << " bytes";
  }
  for (std::size_t at = 0; at < header_size; ++at) {
    for (const char c : {'\0', '9', ' ', '\n', 'z'}) {
      std::string bad = ply;
      bad[at] = c;
      writeBytes(path, bad);
      try {
        const PointCloud cloud = readPly(path, {});
        EXPECT_LE(cloud.size(), 3u);
      } catch (const FileError&) {
      }
    }
  }
}
