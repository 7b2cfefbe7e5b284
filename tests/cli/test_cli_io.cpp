// `volchange info` and `volchange convert` as a user runs them.

#include <volchange/common/cloud_io.h>

#include "../common/test_cloud_io_support.h"
#include "test_support.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

using namespace volchange;
using volchange::test::runVolchange;
using volchange::test::TempDir;
namespace fs = std::filesystem;

namespace {

std::size_t lineCount(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

/// The run failed with \p code and exactly one line on stderr starting with \p prefix.
void expectOneLineError(const test::RunResult& r, int code, const std::string& prefix) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(lineCount(r.err), 1u) << r.err;
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
}

std::vector<std::string> filesIn(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(CliInfo, PrintsFormatCountBoundsFieldsAndShiftAsJson) {
  TempDir dir;
  const std::string path = dir.file("site.ply");
  const PointCloud cloud = test::makeSurveyCloud(1000, true);
  writeCloud(path, cloud);
  const auto r = runVolchange({"info", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"], path);
  EXPECT_EQ(j["format"], "ply");
  EXPECT_EQ(j["version"], "binary_little_endian 1.0");
  EXPECT_EQ(j["point_count"], 1000);
  const Bounds b = cloud.bounds();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["bounds"]["min"][k].get<double>(), b.min[k], 1e-5);
    EXPECT_NEAR(j["bounds"]["max"][k].get<double>(), b.max[k], 1e-5);
  }
  ASSERT_EQ(j["fields"].size(), 4u);
  EXPECT_EQ(j["fields"][0]["name"], "intensity");
  EXPECT_EQ(j["fields"][0]["type"], "uint16");
  EXPECT_EQ(j["fields"][2]["type"], "float64");
  const Eigen::Vector3d shift = ShiftPolicy::automatic().shiftFor(cloud.global(0));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(j["shift"][k].get<double>(), shift[k]);
  EXPECT_EQ(j["double_coordinates"], true);
  EXPECT_TRUE(j["warnings"].is_array());
  EXPECT_TRUE(j["warnings"].empty());

  const auto none = runVolchange({"info", path, "--shift", "none"});
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_EQ(nlohmann::json::parse(none.out)["shift"], nlohmann::json::array({0.0, 0.0, 0.0}));
  const auto fixed = runVolchange({"info", path, "--shift", "512000,5412000,-50"});
  ASSERT_EQ(fixed.exit_code, 0) << fixed.err;
  EXPECT_EQ(nlohmann::json::parse(fixed.out)["shift"], nlohmann::json::array({512000.0, 5412000.0, -50.0}));
}

TEST(CliConvert, PlyToCsvToPcdToAsciiPlyKeepsCoordinatesAndFields) {
  TempDir dir;
  const PointCloud cloud = test::makeSurveyCloud(2000, true);
  writeCloud(dir.file("a.ply"), cloud);
  for (const auto& [in, out] : std::vector<std::pair<std::string, std::string>>{
           {"a.ply", "b.csv"}, {"b.csv", "c.pcd"}, {"c.pcd", "d.ply"}}) {
    std::vector<std::string> args = {"convert", dir.file(in), dir.file(out)};
    if (out == "d.ply") args.push_back("--ascii");
    const auto r = runVolchange(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("2000 points"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("-> " + dir.file(out)), std::string::npos) << r.err;
  }
  EXPECT_EQ(test::readText(dir.file("d.ply")).find("format ascii 1.0"), 4u);
  const PointCloud back = readCloud(dir.file("d.ply"));
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_LT(test::maxGlobalError(cloud, back), 1e-4);
  ASSERT_NE(back.field("intensity"), nullptr);
  EXPECT_EQ(back.field("intensity")->values, cloud.field("intensity")->values);
  EXPECT_EQ(back.field("gps_time")->values, cloud.field("gps_time")->values);
}

TEST(CliErrors, BadInputsExitOneWithAOneLineMessageAndNeverTouchTheOutput) {
  TempDir dir;
  const std::string missing = dir.file("missing.ply");
  expectOneLineError(runVolchange({"info", missing}), 1, "volchange info: error: " + missing + ": ");

  const std::string bad = dir.file("bad.ply");
  std::ofstream(bad) << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n1\n";
  expectOneLineError(runVolchange({"info", bad}), 1, "volchange info: error: " + bad + ": header line 4: ");

  const std::string out = dir.file("out.las");
  std::ofstream(out) << "previous content";
  expectOneLineError(runVolchange({"convert", bad, out}), 1, "volchange convert: error: " + bad + ": header line 4: ");
  EXPECT_EQ(test::readText(out), "previous content");
  EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"bad.ply", "out.las"})) << "no temporary left behind";

  writeCloud(dir.file("good.ply"), test::makeSurveyCloud(10, false));
  expectOneLineError(runVolchange({"convert", dir.file("good.ply"), dir.file("out.docx")}), 1,
                     "volchange convert: error: " + dir.file("out.docx") + ": ");
  EXPECT_FALSE(fs::exists(dir.file("out.docx")));
  expectOneLineError(runVolchange({"info", dir.file("good.ply"), "--shift", "1,2"}), 1, "volchange info: error: shift '1,2'");
}

TEST(CliErrors, UnknownOptionsAndMisplacedOptionsExitTwoNamingThem) {
  TempDir dir;
  writeCloud(dir.file("good.ply"), test::makeSurveyCloud(10, false));
  auto r = runVolchange({"info", dir.file("good.ply"), "--bogus"});
  expectOneLineError(r, 2, "volchange info: error: ");
  EXPECT_NE(r.err.find("--bogus"), std::string::npos) << r.err;
  r = runVolchange({"convert", dir.file("good.ply"), dir.file("x.ply"), "--frobnicate", "3"});
  expectOneLineError(r, 2, "volchange convert: error: ");
  EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  r = runVolchange({"convert", dir.file("good.ply"), dir.file("x.las"), "--ascii"});
  expectOneLineError(r, 2, "volchange convert: error: --ascii");
  r = runVolchange({"convert", dir.file("good.ply"), dir.file("x.ply"), "--las-scale", "0.001"});
  expectOneLineError(r, 2, "volchange convert: error: --las-scale");
  r = runVolchange({"convert", dir.file("good.ply")});
  expectOneLineError(r, 2, "volchange convert: error: ");
  EXPECT_FALSE(fs::exists(dir.file("x.ply")));
  EXPECT_FALSE(fs::exists(dir.file("x.las")));
}

TEST(CliHelp, EachCommandDescribesItselfAndItsOptions) {
  const auto info = runVolchange({"info", "--help"});
  EXPECT_EQ(info.exit_code, 0);
  EXPECT_EQ(info.out.rfind("usage: volchange info FILE", 0), 0u) << info.out;
  EXPECT_NE(info.out.find("--shift"), std::string::npos);
  const auto convert = runVolchange({"convert", "--help"});
  EXPECT_EQ(convert.exit_code, 0);
  EXPECT_EQ(convert.out.rfind("usage: volchange convert IN OUT", 0), 0u) << convert.out;
  for (const char* option : {"--shift", "--ascii", "--las-scale"})
    EXPECT_NE(convert.out.find(option), std::string::npos) << option;
  const auto top = runVolchange({"--help"});
  EXPECT_NE(top.out.find("info"), std::string::npos);
  EXPECT_NE(top.out.find("convert"), std::string::npos);
}

TEST(CliConvert, HalfAMillionUtmPointsFromPlyToLasInUnderASecond) {
  TempDir dir;
  PointCloud cloud = test::makeSurveyCloud(500000, true);
  writeCloud(dir.file("big.ply"), cloud);
  // Best of three: the machine is shared, and the least disturbed run is the one that measures the code.
  double best = 1e30;
  for (int run = 0; run < 3; ++run) {
    const auto r = runVolchange({"convert", dir.file("big.ply"), dir.file("big.las")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::printf("[ measured ] volchange convert, 500,000-point PLY -> LAS: %.3f s wall (%s)\n", r.seconds,
                r.err.substr(0, r.err.size() - 1).c_str());
    best = std::min(best, r.seconds);
  }
  EXPECT_LT(best, 1.0);
  const PointCloud las = readCloud(dir.file("big.las"));
  ASSERT_EQ(las.size(), cloud.size());
  EXPECT_LT(test::maxGlobalError(cloud, las), 1e-3);
}

TEST(CliSharedData, EveryLasFileConvertsToPlyWithTheCoordinatesReadLasGives) {
  VOLCHANGE_REQUIRE_SHARED(las_dir, "las");
  TempDir dir;
  int files = 0;
  for (const auto& e : fs::directory_iterator(las_dir)) {
    if (e.path().extension() != ".las") continue;
    ++files;
    const std::string las = e.path().string();
    const std::string ply = dir.file(e.path().stem().string() + ".ply");
    const auto r = runVolchange({"convert", las, ply});
    ASSERT_EQ(r.exit_code, 0) << las << ": " << r.err;
    const PointCloud a = readCloud(las);
    ReadOptions same;
    same.shift = ShiftPolicy::fixed(a.shift);
    const PointCloud b = readCloud(ply, same);
    ASSERT_EQ(b.size(), a.size()) << las;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(b.points[i], a.points[i]) << las << " point " << i;
    for (const auto& f : a.fields) {
      const ScalarField* g = b.field(f.name);
      ASSERT_NE(g, nullptr) << las << ": " << f.name;
      EXPECT_EQ(g->values, f.values) << las << ": " << f.name;
    }
  }
  EXPECT_GT(files, 10);
}

TEST(CliSharedData, MalformedLasFilesGiveAOneLineErrorOrAPartialReadQuickly) {
  VOLCHANGE_REQUIRE_SHARED(bad_dir, "las-bad");
  for (const auto& e : fs::directory_iterator(bad_dir)) {
    const std::string path = e.path().string();
    const auto r = runVolchange({"info", path});
    std::printf("[ measured ] info %s: exit %d in %.3f s\n", e.path().filename().c_str(), r.exit_code, r.seconds);
    EXPECT_LT(r.seconds, 5.0) << path;
    if (r.exit_code == 0) {
      EXPECT_TRUE(nlohmann::json::accept(r.out)) << path << ": " << r.out;
    } else {
      expectOneLineError(r, 1, "volchange info: error: " + path + ": ");
    }
  }
}
