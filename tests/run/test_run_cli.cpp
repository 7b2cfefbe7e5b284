// `volchange run` as a user runs it: a two-date survey rendered through known cameras (the synthetic UAV block
// over a building), 30% of the building demolished between the dates. From the images alone (priors at RTK
// accuracy, no ground control) the run must measure the removed volume within 5% of the volume of the
// demolished boxes; a rerun reuses what it can and gives the same volumes; bad input fails before any work,
// and a failing stage leaves nothing half-written.

#include <volchange/common/cloud_io.h>
#include <volchange/registration/synthetic_survey_volumes.h>

#include <test_support.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace volchange::test {
namespace {

namespace fs = std::filesystem;
using registration::SyntheticSurvey;

/// Two dates of the default block (12 images of 640 x 480 a date, GSD 5.7 cm), the building 30% demolished on
/// the second, the crate left in place; priors with 5 cm noise per axis (an RTK drone's GPS: the only datum,
/// so its error scales the volumes as the cube of the scale it gives).
const SyntheticSurvey& survey() {
  static TempDir dir;
  static const SyntheticSurvey s =
      registration::renderSurvey(dir.path(), {0.0, 0.3}, Eigen::Vector3d::Zero(), 0.05, 17u);
  return s;
}

std::string writeManifest(const TempDir& dir, const std::vector<std::string>& dates) {
  const std::string path = dir.file("manifest.csv");
  std::ofstream m(path);
  m << "date,images,priors\n";
  for (std::size_t d = 0; d < dates.size(); ++d)
    m << dates[d] << "," << survey().dates[d].folder << "," << survey().dates[d].priors_csv << "\n";
  return path;
}

std::vector<std::string> runArgs(const std::string& manifest, const std::string& out) {
  // The registration as the register tests run it on this block; the dense matching at the images' own size
  // (GSD 5.4 cm). At half the size (GSD 11 cm) the removed volume came out 6.7% over the truth (at the full
  // size 3.5%): the demolished footprint grows by ~2 GSD on each free side (depth edges fattened, leaf
  // quantisation), so the bar holds from the images' own resolution.
  return {"run", manifest, "-o", out, "--threads", "2", "--max-features", "1200", "--neighbours", "6",
          "--focal-px", "582", "--max-image-size", "640", "--gps-sigma", "0.05"};
}

double removedM3(const std::string& out) {
  const auto volumes = nlohmann::json::parse(readText(out + "/volumes.json"));
  return volumes["intervals"][0]["removed_m3"].get<double>();
}

TEST(RunCli, RemovedVolumeFromTheImagesIsWithinFivePercentOfTheDemolishedBoxes) {
  TempDir dir;
  const std::string manifest = writeManifest(dir, {"2024-05-01", "2024-06-12"});
  const std::string out = dir.file("out");
  const RunResult r = runVolchange(runArgs(manifest, out));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  std::printf("%s(%.1f s)\n", r.out.c_str(), r.seconds);

  const auto truth = registration::syntheticVolumeChange(survey(), 0, 1);
  ASSERT_NEAR(truth.removed_m3, 0.3 * 24.0 * 12.0 * 9.0, 1e-9);
  ASSERT_EQ(truth.added_m3, 0.0);
  const double removed = removedM3(out);
  std::printf("removed %.1f m3, truth %.1f m3 (%+.1f%%)\n", removed, truth.removed_m3,
              100.0 * (removed / truth.removed_m3 - 1.0));
  EXPECT_NEAR(removed, truth.removed_m3, 0.05 * truth.removed_m3);
  const auto volumes = nlohmann::json::parse(readText(out + "/volumes.json"));
  // The new facade of the cut is no added solid; what is added is noise at the edges.
  EXPECT_LT(volumes["intervals"][0]["added_m3"].get<double>(), 0.05 * truth.removed_m3);
  EXPECT_EQ(volumes["intervals"][0]["days"].get<int>(), 42);

  // Each stage's outputs where the help says: register's, the dense clouds, the series'.
  for (const char* date : {"2024-05-01", "2024-06-12"}) {
    const std::string d = out + "/" + date;
    EXPECT_TRUE(fs::exists(d + "/sparse/images.txt")) << d;
    EXPECT_TRUE(fs::exists(d + "/poses.csv")) << d;
    const PointCloud dense = readCloud(d + "/dense.ply");
    EXPECT_GT(dense.size(), 100000u) << d;
    EXPECT_NE(dense.field("scalar_views"), nullptr) << d;
  }
  for (const char* f : {"registration.json", "run.json", "volumes.csv", "volumes.svg", "changes_by_date.ply",
                        "changes_top.png", "2024-05-01_2024-06-12/changes.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(out + "/.series-partial"));
  // Progress: the stage, the date and its rank.
  EXPECT_NE(r.err.find("[1/3] registration: date 2024-06-12 (2/2, 12 images)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[2/3] densify: date 2024-05-01 (1/2)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[3/3] series"), std::string::npos) << r.err;

  // A rerun: the registration and the depth maps are reused, the volumes are the same.
  const RunResult again = runVolchange(runArgs(manifest, out));
  ASSERT_EQ(again.exit_code, 0) << again.err << again.out;
  std::printf("rerun: %.1f s\n", again.seconds);
  EXPECT_NE(again.err.find("[1/3] registration: reused"), std::string::npos) << again.err;
  EXPECT_LT(again.seconds, 0.5 * r.seconds);
  EXPECT_DOUBLE_EQ(removedM3(out), removed);
}

TEST(RunCli, DateThatIsNotAnIsoDateFailsBeforeAnyWork) {
  TempDir dir;
  const std::string manifest = writeManifest(dir, {"2024-05-01", "survey2"});
  const RunResult r = runVolchange(runArgs(manifest, dir.file("out")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("date 'survey2' is not an ISO date"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

TEST(RunCli, AnUnreadableImageIsNamedAndNothingIsWritten) {
  TempDir dir;
  const std::string folder = dir.file("images");
  fs::create_directories(folder);
  for (const auto& e : fs::directory_iterator(survey().dates[0].folder)) fs::copy(e.path(), folder / e.path().filename());
  std::ofstream(folder + "/img_99.png") << "not an image";
  std::ofstream(dir.file("manifest.csv")) << "date,images,priors\n2024-05-01," << folder << "," << folder
                                          << "/priors.csv\n2024-06-12," << survey().dates[1].folder << ","
                                          << survey().dates[1].priors_csv << "\n";
  const std::string out = dir.file("out");
  const RunResult r = runVolchange(runArgs(dir.file("manifest.csv"), out));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("img_99.png"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "a failed run left files in " << out;
}

}  // namespace
}  // namespace volchange::test
