// LAZ through the CLI: convert by the extension both ways, info's report of the compression and of a
// COPC file's octree, detect writing its per-point clouds as LAZ.

#include <volchange/common/cloud_io.h>

#include "test_support.h"

#include <nlohmann/json.hpp>

#include <filesystem>

using namespace volchange;
using namespace volchange::test;

TEST(CliLaz, ConvertsBothWaysByTheExtension) {
  VOLCHANGE_REQUIRE_SHARED(las, "las");
  TempDir dir;
  auto r = runVolchange({"convert", "-q", las + "/simple.las", dir.file("s.laz")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = runVolchange({"convert", "-q", "--threads", "2", dir.file("s.laz"), dir.file("s.las")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud a = readCloud(las + "/simple.las"), b = readCloud(dir.file("s.las"));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.global(i), b.global(i));
  EXPECT_LT(std::filesystem::file_size(dir.file("s.laz")), std::filesystem::file_size(las + "/simple.las") / 2);
}

TEST(CliLaz, InfoReportsTheCompressionAndTheCopcOctree) {
  VOLCHANGE_REQUIRE_SHARED(laz, "laz");
  const auto r = runVolchange({"info", laz + "/1.2-with-color.copc.laz"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "laz");
  EXPECT_EQ(j["point_count"], 1065);
  bool laszip = false, hierarchy = false;
  for (const auto& rec : j["las"]["records"]) {
    if (rec.contains("laszip")) laszip = rec["laszip"]["compressor"] == 3 && rec["laszip"]["chunk_size"] == "variable";
    if (rec.contains("copc_hierarchy")) hierarchy = rec["copc_hierarchy"]["points"] == 1065;
  }
  EXPECT_TRUE(laszip);
  EXPECT_TRUE(hierarchy);
}

TEST(CliLaz, DetectWritesItsCloudsAsLaz) {
  VOLCHANGE_REQUIRE_SHARED(bmx, "autzen-bmx");
  TempDir dir;
  const auto r = runVolchange({"detect", "-q", bmx + "/autzen-bmx-2010.las", bmx + "/autzen-bmx-2023.las", "-o",
                               dir.file("out"), "--format", "laz"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud ref = readCloud(dir.file("out/reference.laz"));
  EXPECT_EQ(ref.size(), 829u);
  EXPECT_TRUE(ref.field("scalar_changed"));
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/target.laz")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/changed_voxels.laz")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/reference.ply")));
}
