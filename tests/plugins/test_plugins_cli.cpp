// `volchange plugins list/run` as a user runs them, against `volchange detect` on the same files.
#include "lattice_pair.h"

#include <volchange/common/cloud_io.h>

#include "test_support.h"

#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

using namespace volchange;
using ::testing::HasSubstr;

namespace {

std::vector<double> values(const PointCloud& c, const std::string& name) {
  const ScalarField* f = c.field(name);
  return f ? f->values : std::vector<double>{};
}

}  // namespace

TEST(PluginsCli, ListDescribesActionsAndParameters) {
  const auto r = test::runVolchange({"plugins", "list", "--path", VOLCHANGE_TEST_FIXTURE_DIR});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& p : j["plugins"]) by_name[p["name"]] = p;
  ASSERT_TRUE(by_name.count("detect")) << r.out;
  ASSERT_TRUE(by_name.count("translate"));
  const auto& detect = by_name["detect"]["actions"][0];
  EXPECT_EQ(detect["name"], "detect");
  EXPECT_EQ(detect["inputs"].size(), 2u);
  bool found_depth = false;
  for (const auto& p : detect["parameters"])
    if (p["name"] == "depth") {
      found_depth = true;
      EXPECT_EQ(p["type"], "int");
      EXPECT_EQ(p["range"][1], 15.0);
    }
  EXPECT_TRUE(found_depth);
  EXPECT_EQ(j["errors"].size(), 2u);  // the two fixtures that are no valid plugins
}

TEST(PluginsCli, RunDetectWritesWhatVolchangeDetectWrites) {
  test::TempDir dir;
  test::writeLatticePair(dir.file("ref.ply"), dir.file("tgt.ply"));
  const auto detect = test::runVolchange({"detect", dir.file("ref.ply"), dir.file("tgt.ply"), "-o", dir.file("det"), "-q"});
  ASSERT_EQ(detect.exit_code, 0) << detect.err;
  const auto run = test::runVolchange({"plugins", "run", "detect", "detect", "--in", dir.file("ref.ply"), "--in",
                                       dir.file("tgt.ply"), "--out", dir.file("plug"), "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;

  for (const char* date : {"reference", "target"}) {
    const PointCloud by_detect = readCloud(dir.file("det/") + date + ".ply");
    const PointCloud by_plugin = readCloud(dir.file("plug/") + date + ".ply");
    ASSERT_EQ(by_plugin.size(), by_detect.size());
    const auto changed = values(by_plugin, "changed");
    EXPECT_EQ(changed, values(by_detect, "scalar_changed")) << date;
    EXPECT_GT(std::count(changed.begin(), changed.end(), 1.0), 0) << date;
  }
  const auto summary = nlohmann::json::parse(test::readText(dir.file("plug/values.json")));
  const auto changes = nlohmann::json::parse(test::readText(dir.file("det/changes.json")));
  EXPECT_DOUBLE_EQ(summary["values"]["removed_m3"].get<double>(), changes["removed_m3"].get<double>());
  EXPECT_DOUBLE_EQ(summary["values"]["added_m3"].get<double>(), changes["added_m3"].get<double>());
}

TEST(PluginsCli, ErrorsExitOneWithAMessage) {
  test::TempDir dir;
  const test::LatticePair pair = test::makeLatticePair();
  writeCloud(dir.file("ref.ply"), pair.reference);
  auto r = test::runVolchange({"plugins", "run", "nosuch", "x", "--out", dir.file("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("no plugin named 'nosuch'"));
  r = test::runVolchange({"plugins", "run", "detect", "detect", "--in", dir.file("ref.ply"), "--out", dir.file("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("needs 2 input clouds (reference, target), got 1"));
  r = test::runVolchange({"plugins", "run", "detect", "detect", "--in", dir.file("ref.ply"), "--in", dir.file("ref.ply"),
                          "--out", dir.file("o"), "--param", "depth=99"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("parameter 'depth': 99 is outside [0, 15]"));
  r = test::runVolchange({"plugins", "run", "failing", "fail", "--path", VOLCHANGE_TEST_FIXTURE_DIR, "--in",
                          dir.file("ref.ply"), "--out", dir.file("o")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr("the survey has no overlap with the reference"));
}
