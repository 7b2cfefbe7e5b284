// qVolChange inside the real /usr/bin/CloudCompare, headless: -VOLCHANGE on two generated dates loaded
// with -GLOBAL_SHIFT AUTO (so each date gets its own shift) must mark exactly the points `volchange detect`
// marks on the same files.
#include "lattice_pair.h"

#include <volchange/common/cloud_io.h>

#include "test_support.h"

#include <gmock/gmock.h>

#include <filesystem>
#include <regex>

namespace fs = std::filesystem;
using namespace volchange;

namespace {

constexpr const char* kCloudCompare = "/usr/bin/CloudCompare";

std::vector<double> values(const PointCloud& c, const std::string& name) {
  const ScalarField* f = c.field(name);
  return f ? f->values : std::vector<double>{};
}

// CloudCompare finds user plugins in $XDG_DATA_HOME/CCCorp/CloudCompare/plugins: no root, no install.
test::RunResult runCloudCompare(const test::TempDir& home, const std::vector<std::string>& args) {
  const fs::path plugins = fs::path(home.path()) / "xdg/CCCorp/CloudCompare/plugins";
  fs::create_directories(plugins);
  fs::copy_file(VOLCHANGE_QVOLCHANGE_PLUGIN, plugins / "libQVOLCHANGE_PLUGIN.so", fs::copy_options::overwrite_existing);
  std::vector<std::string> all{"XDG_DATA_HOME=" + home.path() + "/xdg", "HOME=" + home.path(), "QT_QPA_PLATFORM=offscreen",
                               "timeout", "300", kCloudCompare, "-SILENT", "-NO_TIMESTAMP", "-AUTO_SAVE", "OFF"};
  all.insert(all.end(), args.begin(), args.end());
  return test::runProgram("env", all);
}

#define REQUIRE_CLOUDCOMPARE()                                                                      \
  if (std::string(VOLCHANGE_QVOLCHANGE_PLUGIN).empty() || !fs::exists(kCloudCompare))               \
  GTEST_SKIP() << "CloudCompare or qVolChange not built (install cloudcompare: scripts/install-deps.sh)"

}  // namespace

TEST(CloudCompare, VolChangeCommandMatchesVolchangeDetect) {
  REQUIRE_CLOUDCOMPARE();
  test::TempDir dir;
  test::writeLatticePair(dir.file("ref.ply"), dir.file("tgt.ply"));
  const auto detect = test::runVolchange({"detect", dir.file("ref.ply"), dir.file("tgt.ply"), "-o", dir.file("det"), "-q"});
  ASSERT_EQ(detect.exit_code, 0) << detect.err;

  // CloudCompare saves next to its inputs: give it copies in a folder of its own.
  fs::create_directories(dir.file("cc"));
  for (const char* f : {"ref.ply", "tgt.ply"}) fs::copy_file(dir.file(f), dir.file(std::string("cc/") + f));
  const auto cc = runCloudCompare(dir, {"-O", "-GLOBAL_SHIFT", "AUTO", dir.file("cc/ref.ply"), "-O", "-GLOBAL_SHIFT",
                                        "AUTO", dir.file("cc/tgt.ply"), "-VOLCHANGE", "-C_EXPORT_FMT", "PLY",
                                        "-SAVE_CLOUDS"});
  ASSERT_EQ(cc.exit_code, 0) << cc.out << cc.err;
  EXPECT_THAT(cc.out, ::testing::HasSubstr("Plugin found: qVolChange")) << cc.out;
  // The two dates did arrive in different frames.
  std::regex shift_line(R"(recentered! Translation: \(([^)]*)\))");
  std::vector<std::string> shifts;
  for (auto it = std::sregex_iterator(cc.out.begin(), cc.out.end(), shift_line); it != std::sregex_iterator(); ++it)
    shifts.push_back((*it)[1]);
  ASSERT_EQ(shifts.size(), 2u) << cc.out;
  EXPECT_NE(shifts[0], shifts[1]);

  for (const auto& [date, saved] : {std::pair{"reference", "cc/ref.ply"}, std::pair{"target", "cc/tgt.ply"}}) {
    const PointCloud by_detect = readCloud(dir.file("det/") + date + ".ply");
    const PointCloud by_cc = readCloud(dir.file(saved));
    ASSERT_EQ(by_cc.size(), by_detect.size()) << date;
    const auto changed = values(by_cc, "scalar_changed");
    EXPECT_EQ(changed, values(by_detect, "scalar_changed")) << date;
    EXPECT_EQ(values(by_cc, "scalar_change_score").size(), by_cc.size());
    double max_offset = 0.0;
    for (std::size_t i = 0; i < by_cc.size(); ++i) max_offset = std::max(max_offset, (by_cc.global(i) - by_detect.global(i)).norm());
    EXPECT_LT(max_offset, 1e-3) << date << ": CloudCompare kept the points in another order or frame";
    EXPECT_GT(std::count(changed.begin(), changed.end(), 1.0), 0) << date;
  }
  // The volumes in CloudCompare's console are those of `volchange detect`.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cc.out, m, std::regex(R"(removed ([0-9.]+) m3, added ([0-9.]+) m3)"))) << cc.out;
  const std::string changes = test::readText(dir.file("det/changes.json"));
  std::smatch removed;
  ASSERT_TRUE(std::regex_search(changes, removed, std::regex(R"("removed_m3": ([0-9.eE+-]+))")));
  EXPECT_NEAR(std::stod(m[1]), std::stod(removed[1]), 5e-4);
  EXPECT_TRUE(fs::exists(dir.file("cc/ref_CHANGED_VOXELS.ply")));
}

TEST(CloudCompare, VolChangeCommandNeedsTwoClouds) {
  REQUIRE_CLOUDCOMPARE();
  test::TempDir dir;
  writeCloud(dir.file("ref.ply"), test::makeLatticePair().reference);
  const auto cc = runCloudCompare(dir, {"-O", dir.file("ref.ply"), "-VOLCHANGE", "-DEPTH", "9"});
  EXPECT_NE(cc.exit_code, 0);
  EXPECT_THAT(cc.out + cc.err, ::testing::HasSubstr("-VOLCHANGE needs two loaded clouds (reference, then target), got 1"));
}

TEST(CloudCompare, VolChangeCommandRejectsABadValue) {
  REQUIRE_CLOUDCOMPARE();
  test::TempDir dir;
  test::writeLatticePair(dir.file("ref.ply"), dir.file("tgt.ply"));
  const auto cc = runCloudCompare(dir, {"-O", dir.file("ref.ply"), "-O", dir.file("tgt.ply"), "-VOLCHANGE", "-SUBVOXELS", "5"});
  EXPECT_NE(cc.exit_code, 0);
  EXPECT_THAT(cc.out + cc.err, ::testing::HasSubstr("subvoxels"));
}
