// `volchange align` and `volchange accuracy` as a user runs them.

#include "synthetic_site.h"
#include "test_support.h"

#include <volchange/common/cloud_io.h>
#include <volchange/registration/alignment_report.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace reg = volchange::registration;
using volchange::test::makeSite;
using volchange::test::runVolchange;
using volchange::test::SiteOptions;
using volchange::test::TempDir;

TEST(AlignCli, AlignsWritesTransformJsonAndKeepsFields) {
  TempDir dir;
  SiteOptions before, after;
  after.demolished = true;
  const volchange::PointCloud reference = makeSite(before).cloud;
  volchange::PointCloud target = makeSite(after).cloud;
  auto& f = target.addField("classification", volchange::FieldType::UInt8);
  for (std::size_t i = 0; i < target.size(); ++i) f.values[i] = double(i % 7);
  const auto off = volchange::test::displacement(before.origin, {-12.0, 8.0, 1.0}, 2.0, -3.0, 4.0);
  volchange::test::transformGlobal(target, off);
  volchange::writeCloud(dir.file("ref.ply"), reference);
  volchange::writeCloud(dir.file("tgt.ply"), target);

  const auto run = runVolchange({"align", dir.file("ref.ply"), dir.file("tgt.ply"), "-o", dir.file("out/aligned.ply"),
                                 "--max-offset", "25", "--quiet"});
  ASSERT_EQ(run.exit_code, 1) << "the output folder does not exist yet: expected a clear refusal";
  std::filesystem::create_directories(dir.file("out"));
  const auto ok = runVolchange({"align", dir.file("ref.ply"), dir.file("tgt.ply"), "-o", dir.file("out/aligned.ply"),
                                "--max-offset", "25", "--threads", "2", "--quiet"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;

  const reg::SimilarityTransform found = reg::readTransformJson(dir.file("out/transform.json"));
  const auto e = volchange::test::compare(found, off.inverse(), before.origin);
  EXPECT_LT(e.translation, 0.02);
  EXPECT_LT(e.rotation_degrees, 0.01);
  const nlohmann::json j = nlohmann::json::parse(volchange::test::readText(dir.file("out/transform.json")));
  for (const char* key : {"matrix", "translation", "rotation_degrees", "scale", "rms_stable_m", "fraction_used", "iterations",
                          "fine_samples"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j["fraction_used"].get<double>(), 0.2);
  // The precision the fit claims is on the scale of what it reached: under the targets, not zero.
  const auto& sd = j["predicted_standard_deviation"];
  EXPECT_GT(sd["yaw_degrees"].get<double>(), 0.0) << sd;
  EXPECT_LT(sd["yaw_degrees"].get<double>(), 0.01) << sd;
  EXPECT_LT(std::max({sd["x_m"].get<double>(), sd["y_m"].get<double>(), sd["z_m"].get<double>()}), 0.02) << sd;

  const volchange::PointCloud aligned = volchange::readCloud(dir.file("out/aligned.ply"));
  ASSERT_EQ(aligned.size(), target.size());
  ASSERT_NE(aligned.field("classification"), nullptr);
  EXPECT_EQ(aligned.field("classification")->values, f.values);
  for (std::size_t i = 0; i < aligned.size(); i += 5003)
    EXPECT_LT((aligned.global(i) - off.inverse()(target.global(i))).norm(), 0.03);
}

TEST(AlignCli, RefusesEmptyAndNonOverlappingClouds) {
  TempDir dir;
  SiteOptions o;
  volchange::PointCloud site = makeSite(o).cloud;
  volchange::writeCloud(dir.file("site.ply"), site);
  volchange::PointCloud empty;
  empty.shift = o.origin;
  volchange::writeCloud(dir.file("empty.ply"), empty);
  volchange::test::transformGlobal(site, volchange::test::displacement(o.origin, {0, 800, 0}, 0, 0, 0));
  volchange::writeCloud(dir.file("far.ply"), site);

  const auto e = runVolchange({"align", dir.file("site.ply"), dir.file("empty.ply"), "-o", dir.file("a.ply"), "-q"});
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.err.find("empty"), std::string::npos) << e.err;
  const auto f = runVolchange({"align", dir.file("site.ply"), dir.file("far.ply"), "-o", dir.file("a.ply"),
                               "--max-offset", "20", "-q"});
  EXPECT_EQ(f.exit_code, 1);
  EXPECT_NE(f.err.find("do not overlap"), std::string::npos) << f.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("a.ply")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("transform.json")));
  const auto m = runVolchange({"align", dir.file("site.ply"), dir.file("far.ply"), "-o", dir.file("a.ply"),
                               "--model", "affine"});
  EXPECT_NE(m.exit_code, 0);
  EXPECT_NE(m.err.find("affine"), std::string::npos) << m.err;
  const auto t = runVolchange({"align", dir.file("site.ply"), dir.file("far.ply"), "-o", dir.file("a.ply"),
                               "--threads", "-1"});
  EXPECT_NE(t.exit_code, 0);
  EXPECT_NE(t.err.find("--threads"), std::string::npos) << t.err;
}

TEST(AccuracyCli, WritesJsonErrorMapAndHistogram) {
  TempDir dir;
  SiteOptions o;
  o.size = 40.0;
  o.spacing = 0.4;
  const volchange::PointCloud reference = makeSite(o).cloud;
  o.seed = 5;
  volchange::PointCloud cloud = makeSite(o).cloud;
  volchange::test::transformGlobal(cloud, volchange::test::displacement(o.origin, {0, 0, 0.04}, 0, 0, 0));
  volchange::writeCloud(dir.file("ref.ply"), reference);
  volchange::writeCloud(dir.file("cloud.ply"), cloud);

  const auto r = runVolchange({"accuracy", dir.file("cloud.ply"), dir.file("ref.ply"), "-o", dir.file("acc"), "-q",
                               "--region", "511981,5402997.5,100,512002,5403004.5,140"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["signed"]["mean"].get<double>(), 0.04, 0.004) << r.out;
  for (const char* k : {"mean", "std", "median", "p95", "rms"}) EXPECT_TRUE(j["absolute"].contains(k)) << k;
  const volchange::PointCloud map = volchange::readCloud(dir.file("acc/error_map.ply"));
  ASSERT_NE(map.field("distance"), nullptr);
  ASSERT_NE(map.field("red"), nullptr);
  EXPECT_EQ(map.size(), cloud.size());
  EXPECT_NE(volchange::test::readText(dir.file("acc/histogram.svg")).find("<svg"), std::string::npos);

  const auto icp = runVolchange({"accuracy", dir.file("cloud.ply"), dir.file("ref.ply"), "-o", dir.file("acc2"), "-q", "--icp"});
  ASSERT_EQ(icp.exit_code, 0) << icp.err;
  const nlohmann::json k = nlohmann::json::parse(icp.out);
  EXPECT_TRUE(k["offset_removed"].get<bool>());
  EXPECT_NEAR(k["offset"]["translation"][2].get<double>(), -0.04, 0.004) << icp.out;
  EXPECT_NEAR(k["signed"]["mean"].get<double>(), 0.0, 0.004) << icp.out;

  const auto bad = runVolchange({"accuracy", dir.file("cloud.ply"), dir.file("ref.ply"), "--region", "1,2,3"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("six numbers"), std::string::npos) << bad.err;
}
