// LAZ (LASzip-compressed LAS): the shared LAZ files read to the points and fields of their
// uncompressed twins, every writable point format round-trips LAS -> LAZ -> cloud exactly, and laz-perf
// (LASzip compiled to WebAssembly, from npm) decodes what volchange writes to the same point records.

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/las_io.h>

#include "test_las_fixtures.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <tuple>

using namespace volchange;
using namespace volchange::test;

namespace {

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.global(i), b.global(i)) << "point " << i;
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (const ScalarField& f : a.fields) {
    SCOPED_TRACE(f.name);
    const ScalarField* g = b.field(f.name);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->type, f.type);
    ASSERT_EQ(g->values, f.values);
  }
}

/// A copy of \p c written as point \p format: fields the format lacks dropped, NIR added for 8.
PointCloud asFormat(PointCloud c, int format) {
  auto layout = std::make_shared<LasLayout>(*c.source.las);
  layout->point_format = static_cast<std::uint8_t>(format);
  layout->version_minor = format >= 6 ? 4 : 2;
  c.source.las = layout;
  auto drop = [&](const char* name) {
    c.fields.erase(std::remove_if(c.fields.begin(), c.fields.end(), [&](const ScalarField& f) { return f.name == name; }),
                   c.fields.end());
  };
  if (format == 0 || format == 2) drop("gps_time");
  if (format == 0 || format == 1 || format == 6) {
    drop("red");
    drop("green");
    drop("blue");
  }
  if (format == 8 && !c.field("nir")) {
    ScalarField& nir = c.addField("nir", FieldType::UInt16);
    for (std::size_t i = 0; i < c.size(); ++i) nir.values[i] = static_cast<double>((i * 7919) % 4096);
  }
  return c;
}

/// \p c with return numbers and numbers of returns cycling through [0, top) independently.
PointCloud withEveryReturn(PointCloud c, int top) {
  for (const char* name : {"return_number", "number_of_returns"}) {
    ScalarField& f = c.addField(name, FieldType::UInt8);
    for (std::size_t i = 0; i < c.size(); ++i)
      f.values[i] = static_cast<double>(name[0] == 'r' ? (i * 7 + i / 5) % top : (i / 3) % top);
  }
  return c;
}

std::string bytesOf(const std::string& path) { return readText(path); }

/// The point records of a LAS file, straight from its bytes.
std::string lasRecords(const std::string& path) {
  const std::string b = bytesOf(path);
  const auto offset = peek<std::uint32_t>(b, header::kOffsetToPoints);
  return b.substr(offset);
}

}  // namespace

TEST(LazRead, SharedLazFilesMatchSimpleLas) {
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  const PointCloud twin = readCloud(las + "/simple.las");
  for (const char* name : {"simple.laz", "laszip-generated.laz", "liblas-generated.laz",
                           "laszip-generated_with2bytespadding.laz"}) {
    SCOPED_TRACE(name);
    const PointCloud c = readCloud(laz + "/" + name);
    EXPECT_EQ(c.source.format, "laz");
    EXPECT_EQ(c.source.las->point_format, 3);
    expectSameCloud(twin, c);
  }
}

TEST(LazRead, CopcIsTheColorFileReorderedWithItsCopcRecordsKept) {
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  const PointCloud copc = readCloud(laz + "/1.2-with-color.copc.laz");
  const PointCloud twin = readCloud(las + "/1.2-with-color.las");
  EXPECT_EQ(copc.source.las->point_format, 7);
  ASSERT_EQ(copc.size(), twin.size());
  using Key = std::tuple<double, double, double, double, double, double, double>;
  auto keys = [](const PointCloud& c) {
    std::vector<Key> k;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d p = c.global(i);
      auto mm = [](double v) { return std::round(v * 1000.0); };  // the two files' scales differ below 1 mm
      k.emplace_back(mm(p.x()), mm(p.y()), mm(p.z()), c.field("intensity")->values[i], c.field("red")->values[i],
                     c.field("green")->values[i], c.field("gps_time")->values[i]);
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  EXPECT_EQ(keys(copc), keys(twin));
  bool info = false, hierarchy = false;
  for (const LasVlr& v : copc.source.las->vlrs) {
    info |= v.user_id == "copc" && v.record_id == 1 && !v.extended;
    hierarchy |= v.user_id == "copc" && v.record_id == 1000 && v.extended;
  }
  EXPECT_TRUE(info);
  EXPECT_TRUE(hierarchy);
}

TEST(LazRead, CompressorOneIsRefusedNamingIt) {
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  const std::string path = laz + "/simple-laszip-compressor-version-1.2r0.laz";
  try {
    readCloud(path);
    FAIL() << "read";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_NE(std::string(e.what()).find("compressor 1"), std::string::npos) << e.what();
  }
}

TEST(LazWrite, EveryWritableFormatRoundTripsExactly) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  VOLCHANGE_REQUIRE_SHARED(bmx, "autzen-bmx");
  TempDir dir;
  const PointCloud legacy = readCloud(las + "/sample_c.las");
  const PointCloud extended = readCloud(bmx + "/autzen-bmx-2010.las");
  for (int format : {0, 1, 2, 3, 6, 7, 8}) {
    SCOPED_TRACE(format);
    const PointCloud c = asFormat(format < 6 ? legacy : extended, format);
    writeCloud(dir.file("a.laz"), c);
    writeCloud(dir.file("a.las"), c);
    const PointCloud d = readCloud(dir.file("a.laz"));
    EXPECT_EQ(d.source.las->point_format, format);
    expectSameCloud(readCloud(dir.file("a.las")), d);
    // LAZ -> LAS writes the records LAS -> LAS does.
    writeCloud(dir.file("b.las"), d);
    EXPECT_EQ(lasRecords(dir.file("b.las")), lasRecords(dir.file("a.las")));
  }
}

TEST(LazWrite, ExtraBytesAndManyChunksRoundTrip) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  TempDir dir;
  PointCloud c = readCloud(las + "/extrabytes.las");
  // 130,000 points: three chunks of 50,000 and a short one.
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < 130000; ++i) idx.push_back((i * 37) % c.size());
  PointCloud big = c.subset(idx);
  big.source = c.source;
  writeCloud(dir.file("a.laz"), big);
  const PointCloud d = readCloud(dir.file("a.laz"));
  expectSameCloud(big, d);
}

TEST(LazWrite, SizeIsWithinFivePercentOfLaszip) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  TempDir dir;
  writeCloud(dir.file("simple.laz"), readCloud(las + "/simple.las"));
  const auto ours = std::filesystem::file_size(dir.file("simple.laz"));
  const auto laszip = std::filesystem::file_size(laz + "/simple.laz");
  EXPECT_LE(static_cast<double>(ours), 1.05 * static_cast<double>(laszip));
}

// Every return number with every number of returns, valid or not (r = 0, n = 0, r > n), round-trips.
TEST(LazWrite, EveryReturnCombinationRoundTrips) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  TempDir dir;
  for (int format : {1, 6}) {
    SCOPED_TRACE(format);
    const PointCloud c = withEveryReturn(asFormat(readCloud(las + "/sample_c.las"), format), format < 6 ? 8 : 16);
    writeCloud(dir.file("r.laz"), c);
    writeCloud(dir.file("r.las"), c);
    expectSameCloud(readCloud(dir.file("r.las")), readCloud(dir.file("r.laz")));
  }
}

TEST(LazWrite, WaveformFormatsAreRefused) {
  PointCloud c = boxCloud(3);
  auto layout = std::make_shared<LasLayout>();
  layout->point_format = 4;
  layout->version_minor = 3;
  c.source.las = layout;
  TempDir dir;
  EXPECT_THROW(writeCloud(dir.file("w.laz"), c), Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("w.laz")));
}

// laz-perf is installed by scripts/install-deps.sh into .deps/node (npm); without node or it, skipped.
TEST(LazPerf, DecodesWhatVolchangeWritesToTheSameRecords) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  const std::string modules = std::string(VOLCHANGE_SOURCE_DIR) + "/.deps/node/node_modules";
  if (!std::filesystem::exists(modules + "/laz-perf") || runProgram("node", {"--version"}).exit_code != 0)
    GTEST_SKIP() << "node or laz-perf (" << modules << ") is absent: run scripts/install-deps.sh";
  setenv("NODE_PATH", modules.c_str(), 1);
  const std::string script = std::string(VOLCHANGE_SOURCE_DIR) + "/bench/laz/lazperf_decode.js";
  TempDir dir;
  struct Case {
    std::string name;
    PointCloud cloud;
  };
  std::vector<Case> cases;
  cases.push_back({"f3", readCloud(las + "/sample_c.las")});
  cases.push_back({"f1", asFormat(readCloud(las + "/sample_c.las"), 1)});
  cases.push_back({"f7copc", readCloud(laz + "/1.2-with-color.copc.laz")});
  cases.push_back({"f6", asFormat(readCloud(laz + "/1.2-with-color.copc.laz"), 6)});
  cases.push_back({"f8", asFormat(readCloud(laz + "/1.2-with-color.copc.laz"), 8)});
  // Every return number with every number of returns, valid or not (r = 0, n = 0, r > n): both coders
  // must use LASzip's contexts for all of them.
  cases.push_back({"returns_f6", withEveryReturn(asFormat(readCloud(las + "/sample_c.las"), 6), 16)});
  cases.push_back({"returns_f1", withEveryReturn(asFormat(readCloud(las + "/sample_c.las"), 1), 8)});
  for (const Case& k : cases) {
    SCOPED_TRACE(k.name);
    writeCloud(dir.file(k.name + ".laz"), k.cloud);
    writeCloud(dir.file(k.name + ".las"), k.cloud);
    const RunResult r = runProgram("node", {script, dir.file(k.name + ".laz"), dir.file(k.name + ".rec")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string rec = bytesOf(dir.file(k.name + ".rec"));
    ASSERT_FALSE(rec.empty());
    EXPECT_TRUE(rec == lasRecords(dir.file(k.name + ".las")).substr(0, rec.size()));  // EVLRs follow the records
  }
  // And volchange reads laz-perf's view of LASzip's own file alike.
  const RunResult r = runProgram("node", {script, laz + "/simple.laz", dir.file("simple.rec")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  writeCloud(dir.file("simple.las"), readCloud(laz + "/simple.laz"));
  EXPECT_EQ(bytesOf(dir.file("simple.rec")), lasRecords(dir.file("simple.las")));
}
