// `volchange series` as a user runs it, on a small generated series with analytic volumes: a building
// loses its top storey, then the rest, while a heap of rubble appears beside it.

#include "test_support.h"

#include <volchange/common/cloud_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace volchange::test {
namespace {

namespace fs = std::filesystem;

constexpr double kSpacing = 0.2, kNoise = 0.02;
const Eigen::Vector3d kOrigin(512000.0, 5403000.0, 120.0);

class Sampler {
 public:
  explicit Sampler(std::uint32_t seed) : rng_(seed) {}
  void rect(PointCloud& c, double x0, double y0, double x1, double y1, double z, double bx0 = 0, double by0 = 0,
            double bx1 = 0, double by1 = 0) {
    std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
    for (long i = 0, n = std::lround((x1 - x0) * (y1 - y0) / (kSpacing * kSpacing)); i < n; ++i) {
      const double x = ux(rng_), y = uy(rng_);
      if (x > bx0 && x < bx1 && y > by0 && y < by1) continue;  // under a building: not seen
      add(c, {x, y, z}, Eigen::Vector3d::UnitZ());
    }
  }
  void box(PointCloud& c, double x0, double y0, double x1, double y1, double height) {
    rect(c, x0, y0, x1, y1, height);
    const double xs[5] = {x0, x1, x1, x0, x0}, ys[5] = {y0, y0, y1, y1, y0};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d a(xs[k], ys[k]), b(xs[k + 1], ys[k + 1]);
      const double length = (b - a).norm();
      const Eigen::Vector3d normal((b - a).y() / length, -(b - a).x() / length, 0.0);
      std::uniform_real_distribution<double> ut(0, 1), uz(0, height);
      for (long i = 0, n = std::lround(length * height / (kSpacing * kSpacing)); i < n; ++i) {
        const Eigen::Vector2d p = a + ut(rng_) * (b - a);
        add(c, {p.x(), p.y(), uz(rng_)}, normal);
      }
    }
  }
  void cone(PointCloud& c, double cx, double cy, double r, double h) {
    std::uniform_real_distribution<double> u(0, 1);
    for (long i = 0, n = std::lround(M_PI * r * std::hypot(r, h) / (kSpacing * kSpacing)); i < n; ++i) {
      const double rho = r * std::sqrt(u(rng_)), t = 2 * M_PI * u(rng_);
      add(c, {cx + rho * std::cos(t), cy + rho * std::sin(t), h * (1 - rho / r)},
          Eigen::Vector3d(h * std::cos(t), h * std::sin(t), r).normalized());
    }
  }

 private:
  void add(PointCloud& c, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    std::normal_distribution<double> noise(0, kNoise);
    c.points.push_back((p + noise(rng_) * n).cast<float>());
  }
  std::mt19937 rng_;
};

struct SmallSeries {
  std::string manifest;
  double removed[2] = {12.0 * 10.0 * 3.0, 12.0 * 10.0 * 6.0};
  double added[2] = {0.0, M_PI * 4.0 * 4.0 * 2.0 / 3.0};
};

SmallSeries writeSmallSeries(const std::string& dir) {
  SmallSeries s;
  Sampler sampler(7);
  const double bx0 = 14.3, by0 = 15.6, bx1 = 26.3, by1 = 25.6;  // 12 x 10 m
  PointCloud dates[3];
  for (auto& c : dates) c.shift = kOrigin;
  sampler.rect(dates[0], 0, 0, 40, 40, 0.0, bx0, by0, bx1, by1);
  sampler.box(dates[0], bx0, by0, bx1, by1, 9.0);
  sampler.rect(dates[1], 0, 0, 40, 40, 0.0, bx0, by0, bx1, by1);
  sampler.box(dates[1], bx0, by0, bx1, by1, 6.0);
  sampler.rect(dates[2], 0, 0, 40, 40, 0.0, 2.0, 2.0, 10.0, 10.0);  // the heap hides the ground under it
  sampler.cone(dates[2], 6.0, 6.0, 4.0, 2.0);
  fs::create_directories(dir + "/clouds");
  const char* names[3] = {"clouds/a.ply", "clouds/b.las", "clouds/c.ply"};
  for (int i = 0; i < 3; ++i) writeCloud(dir + "/" + names[i], dates[i]);
  s.manifest = dir + "/manifest.csv";
  std::ofstream(s.manifest) << "date,path\n2022-05-02," << names[0] << "\n2022-05-16," << names[1]
                            << "\n2022-06-10," << names[2] << "\n";
  return s;
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(readText(path));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f);
    rows.push_back(row);
  }
  return rows;
}

/// Width and height from a PNG's IHDR, 0 x 0 when it is not a PNG.
std::pair<int, int> pngSize(const std::string& path) {
  const std::string b = readText(path);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0 || b.compare(12, 4, "IHDR") != 0) return {0, 0};
  auto be = [&](int at) {
    return (int(uint8_t(b[at])) << 24) | (int(uint8_t(b[at + 1])) << 16) | (int(uint8_t(b[at + 2])) << 8) | int(uint8_t(b[at + 3]));
  };
  return {be(16), be(20)};
}

TEST(CliSeries, VolumesMatchTheAnalyticSeriesAndEveryOutputIsThere) {
  TempDir dir;
  const SmallSeries s = writeSmallSeries(dir.path());
  const std::string out = dir.file("out");
  const RunResult r = runVolchange({"series", s.manifest, "-o", out, "--quiet", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::cout << r.out;
  EXPECT_NE(r.out.find("2022-05-16"), std::string::npos) << "the table is printed";

  const auto rows = readCsv(out + "/volumes.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"from", "to", "days", "removed_m3", "added_m3", "cumulative_removed_m3",
                                               "removed_m3_per_day", "removed_m3_lo95", "removed_m3_hi95",
                                               "added_m3_lo95", "added_m3_hi95", "cumulative_removed_m3_lo95",
                                               "cumulative_removed_m3_hi95"}));
  EXPECT_EQ(rows[1][0], "2022-05-02");
  EXPECT_EQ(rows[1][1], "2022-05-16");
  EXPECT_EQ(rows[1][2], "14");
  EXPECT_EQ(rows[2][2], "25");
  double cumulative = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double removed = std::stod(rows[i + 1][3]), added = std::stod(rows[i + 1][4]);
    cumulative += removed;
    EXPECT_NEAR(removed, s.removed[i], 0.05 * s.removed[i]) << "interval " << i + 1;
    EXPECT_NEAR(added, s.added[i], 0.15 * s.added[i] + 0.01 * s.removed[i]) << "interval " << i + 1;
    EXPECT_NEAR(std::stod(rows[i + 1][5]), cumulative, 0.01);
    EXPECT_NEAR(std::stod(rows[i + 1][6]), removed / std::stod(rows[i + 1][2]), 1e-3);
    // The 95% intervals hold the estimates, and the analytic volumes of this series.
    const double lo = std::stod(rows[i + 1][7]), hi = std::stod(rows[i + 1][8]);
    EXPECT_LE(lo, removed);
    EXPECT_GE(hi, removed);
    EXPECT_LE(lo, s.removed[i]) << "interval " << i + 1;
    EXPECT_GE(hi, s.removed[i]) << "interval " << i + 1;
    EXPECT_LE(std::stod(rows[i + 1][9]), added);
    EXPECT_GE(std::stod(rows[i + 1][10]), added);
    EXPECT_LE(std::stod(rows[i + 1][11]), cumulative);
    EXPECT_GE(std::stod(rows[i + 1][12]), cumulative);
  }
  // The cumulative interval is at least as wide as its last pair's.
  EXPECT_GE(std::stod(rows[2][12]) - std::stod(rows[2][11]), std::stod(rows[2][8]) - std::stod(rows[2][7]));

  const auto json = nlohmann::json::parse(readText(out + "/volumes.json"));
  ASSERT_EQ(json.at("intervals").size(), 2u);
  EXPECT_NEAR(json.at("totals").at("removed_m3").get<double>(), cumulative, 0.01);
  EXPECT_EQ(json.at("totals").at("days").get<int>(), 39);
  const auto total_ci = json.at("totals").at("removed_m3_ci95");
  ASSERT_EQ(total_ci.size(), 2u);
  EXPECT_LE(total_ci[0].get<double>(), cumulative);
  EXPECT_GE(total_ci[1].get<double>(), cumulative);
  for (const auto& interval : json.at("intervals")) {
    EXPECT_GT(interval.at("removed_m3_sigma").get<double>(), 0.0);
    EXPECT_EQ(interval.at("removed_m3_ci95").size(), 2u);
    EXPECT_EQ(interval.at("cumulative_removed_m3_ci95").size(), 2u);
  }
  const std::string table = r.out;
  EXPECT_NE(table.find("removed_95%"), std::string::npos) << "the printed table gives the intervals";

  const std::string svg = readText(out + "/volumes.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("cumulative removed volume"), std::string::npos);
  EXPECT_NE(svg.find("m&#179;/day"), std::string::npos);

  for (const char* pair : {"2022-05-02_2022-05-16", "2022-05-16_2022-06-10"}) {
    const auto changes = nlohmann::json::parse(readText(out + "/" + pair + "/changes.json"));
    for (const char* volume : {"removed_m3", "added_m3"}) {
      const auto ci = changes.at(std::string(volume) + "_ci95");
      ASSERT_EQ(ci.size(), 2u) << pair;
      EXPECT_LE(ci[0].get<double>(), changes.at(volume).get<double>()) << pair << " " << volume;
      EXPECT_GE(ci[1].get<double>(), changes.at(volume).get<double>()) << pair << " " << volume;
      EXPECT_GE(changes.at(std::string(volume) + "_sigma").get<double>(), 0.0) << pair;
    }
    EXPECT_GT(changes.at("volume_uncertainty").at("registration_sigma_m").get<double>(), -1.0);
    EXPECT_NE(readText(out + "/" + pair + "/report.txt").find("95% interval"), std::string::npos) << pair;
  }
  for (const char* pair : {"2022-05-02_2022-05-16", "2022-05-16_2022-06-10"})
    for (const char* f : {"reference.ply", "target.ply", "changed_voxels.ply", "height_change.tif", "height_change.csv", "changes.json"})
      EXPECT_TRUE(fs::exists(out + "/" + pair + "/" + f)) << pair << "/" << f;

  const PointCloud changes = readCloud(out + "/changes_by_date.ply");
  ASSERT_GT(changes.size(), 1000u);
  EXPECT_NEAR(changes.shift.x(), kOrigin.x(), 1e3) << "global coordinates restored";
  const ScalarField* interval = changes.field("scalar_change_interval");
  ASSERT_NE(interval, nullptr);
  for (const char* c : {"red", "green", "blue"}) EXPECT_NE(changes.field(c), nullptr) << c;
  EXPECT_EQ(std::set<double>(interval->values.begin(), interval->values.end()), (std::set<double>{1.0, 2.0}));

  for (const char* png : {"changes_top.png", "changes_oblique.png"}) {
    const auto [w, h] = pngSize(out + "/" + png);
    EXPECT_GT(w, 100) << png;
    EXPECT_GT(h, 100) << png;
    // An empty (all-white) frame of that size compresses to a few kB; drawn points do not.
    EXPECT_GT(fs::file_size(out + "/" + png), 20000u) << png;
  }
}

// The sample series (0.3 m spacing) puts its first pair's automatic depth a level coarser than the others'
// (2.5 m leaf against 1.25 m: the density sits on the detector's bar), which measured it at +3.9%. A series is
// measured at one level: that pair is run again at the series' leaf.
TEST(CliSeries, EveryIntervalIsMeasuredAtTheSeriesLeaf) {
  TempDir dir;
  const std::string out = dir.file("out");
  const RunResult r = runVolchange({"series", sourcePath("sample_data/demolition/manifest.csv"), "-o", out, "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto truth = nlohmann::json::parse(readText(sourcePath("sample_data/demolition/truth.json"))).at("intervals");
  const auto json = nlohmann::json::parse(readText(out + "/volumes.json"));
  const auto& intervals = json.at("intervals");
  ASSERT_EQ(intervals.size(), 3u);
  const double series_leaf = json.at("leaf_size_m").get<double>();
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const double leaf = intervals[i].at("leaf_size_m").get<double>();
    EXPECT_LT(std::max(leaf, series_leaf) / std::min(leaf, series_leaf), std::sqrt(2.0)) << "interval " << i + 1;
    const std::string pair = intervals[i].at("from").get<std::string>() + "_" + intervals[i].at("to").get<std::string>();
    const auto changes = nlohmann::json::parse(readText(out + "/" + pair + "/changes.json"));
    EXPECT_DOUBLE_EQ(changes.at("leaf_size_m").get<double>(), leaf) << pair << "'s folder holds the interval's run";
    EXPECT_DOUBLE_EQ(changes.at("removed_m3").get<double>(), intervals[i].at("removed_m3").get<double>()) << pair;
  }
  const double removed = intervals[0].at("removed_m3").get<double>();
  const double expected = truth[0].at("removed_m3").get<double>();
  EXPECT_NEAR(removed, expected, 0.02 * expected);
}

TEST(CliDetect, TolerancesGivenOnTheCommandLineAreUsedAndRecorded) {
  TempDir dir;
  const SmallSeries s = writeSmallSeries(dir.path());
  const std::string out = dir.file("det");
  const RunResult r = runVolchange({"detect", dir.file("clouds/a.ply"), dir.file("clouds/c.ply"), "-o", out, "--quiet",
                                    "--surface-distance", "0.3", "--plane-distance", "0.08", "--max-hole-size", "0",
                                    "--registration-residual", "0.05"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto changes = nlohmann::json::parse(readText(out + "/changes.json"));
  EXPECT_DOUBLE_EQ(changes.at("surface_distance_m").get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(changes.at("plane_distance_m").get<double>(), 0.08);
  EXPECT_DOUBLE_EQ(changes.at("max_hole_size_m").get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(changes.at("volume_uncertainty").at("registration_residual_m").get<double>(), 0.05);
  EXPECT_NEAR(changes.at("volume_uncertainty").at("registration_sigma_m").get<double>(), 0.05 / std::sqrt(3.0), 0.05)
      << "at least the residual's vertical share";
  EXPECT_GE(changes.at("volume_uncertainty").at("registration_sigma_m").get<double>(), 0.05 / std::sqrt(3.0) - 1e-9);
  const double removed = s.removed[0] + s.removed[1];  // the whole building, first to last date
  EXPECT_NEAR(changes.at("removed_m3").get<double>(), removed, 0.05 * removed);

  const RunResult bad = runVolchange({"detect", dir.file("clouds/a.ply"), dir.file("clouds/c.ply"), "-o",
                                      dir.file("bad"), "--quiet", "--plane-distance", "-1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("plane_distance"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir.file("bad/changes.json")));
}

// GDAL is a module loaded at run time (volchange/common/geotiff.h): without it the raster fails with the folder
// looked in, and leaves neither a raster nor a changes.json that would pass for a complete run.
TEST(CliDetect, WithoutItsGdalModuleTheRasterIsAnErrorNamingWhereItWasLookedFor) {
  TempDir dir;
  writeSmallSeries(dir.path());
  const std::string out = dir.file("det");
  ASSERT_EQ(setenv("VOLCHANGE_MODULE_DIR", dir.file("no-modules-here").c_str(), 1), 0);
  const RunResult r = runVolchange({"detect", dir.file("clouds/a.ply"), dir.file("clouds/c.ply"), "-o", out, "--quiet"});
  unsetenv("VOLCHANGE_MODULE_DIR");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("libvolchange_gdal.so"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no-modules-here"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/height_change.tif"));
  EXPECT_FALSE(fs::exists(out + "/changes.json"));
}

// A run into a folder that holds an earlier run's outputs replaces them all: with no change there is no
// raster, and the earlier one must not stay to pass for this run's.
TEST(CliDetect, ARunWithoutChangeLeavesNoRasterOfAnEarlierRun) {
  TempDir dir;
  writeSmallSeries(dir.path());
  const std::string out = dir.file("det");
  const RunResult changed = runVolchange({"detect", dir.file("clouds/a.ply"), dir.file("clouds/c.ply"), "-o", out, "--quiet"});
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  ASSERT_TRUE(fs::exists(out + "/height_change.tif"));
  const RunResult same = runVolchange({"detect", dir.file("clouds/a.ply"), dir.file("clouds/a.ply"), "-o", out, "--quiet"});
  ASSERT_EQ(same.exit_code, 0) << same.err;
  const nlohmann::json changes = nlohmann::json::parse(std::ifstream(out + "/changes.json"));
  ASSERT_EQ(changes.at("removed_m3").get<double>(), 0.0) << "a cloud against itself";
  EXPECT_EQ(changes.at("removed_m3_ci95"), nlohmann::json::array({0.0, 0.0}));
  EXPECT_FALSE(fs::exists(out + "/height_change.tif"));
}

TEST(CliSeries, BadManifestLineIsAnErrorWithItsLineNumber) {
  TempDir dir;
  std::ofstream(dir.file("manifest.csv")) << "date,path\n2022-05-02,a.ply\n2022-13-40,b.ply\n";
  const RunResult r = runVolchange({"series", dir.file("manifest.csv"), "-o", dir.file("out"), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2022-13-40"), std::string::npos) << r.err;
}

TEST(CliSeries, DatesMustIncreaseAndCloudsMustExist) {
  TempDir dir;
  std::ofstream(dir.file("m1.csv")) << "date,path\n2022-05-02,a.ply\n2022-05-01,b.ply\n";
  RunResult r = runVolchange({"series", dir.file("m1.csv"), "-o", dir.file("out"), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("increase"), std::string::npos) << r.err;
  std::ofstream(dir.file("m2.csv")) << "date,path\n2022-05-02,missing-a.ply\n2022-05-09,missing-b.ply\n";
  r = runVolchange({"series", dir.file("m2.csv"), "-o", dir.file("out"), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing-a.ply"), std::string::npos) << r.err;
  std::ofstream(dir.file("m3.csv")) << "when,file\n";
  r = runVolchange({"series", dir.file("m3.csv"), "-o", dir.file("out"), "--quiet"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("line 1"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace volchange::test
