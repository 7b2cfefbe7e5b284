// writeSeries -> readSeries, the generator program, and the known transforms.
#include <test_support.h>

#include <volchange/common/error.h>
#include <volchange/scene/demolition_scene.h>
#include <volchange/scene/known_transform.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace volchange::scene {
namespace {

Series smallSeries() {
  SceneOptions o;
  o.scale = 0.4;
  o.point_spacing = 0.25;
  o.dates = 3;
  return generateDemolitionSeries(o);
}

void expectSameSeries(const Series& a, const Series& b, double tolerance) {
  ASSERT_EQ(a.dates.size(), b.dates.size());
  ASSERT_EQ(a.intervals.size(), b.intervals.size());
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.options.seed, b.options.seed);
  EXPECT_EQ(a.options.point_spacing, b.options.point_spacing);
  for (std::size_t d = 0; d < a.dates.size(); ++d) {
    const SurveyDate &x = a.dates[d], &y = b.dates[d];
    EXPECT_EQ(x.date, y.date);
    EXPECT_EQ(x.cloud.shift, y.cloud.shift);
    ASSERT_EQ(x.cloud.size(), y.cloud.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < x.cloud.size(); ++i) worst = std::max(worst, (x.cloud.global(i) - y.cloud.global(i)).norm());
    EXPECT_LE(worst, tolerance) << x.date;
    EXPECT_EQ(x.point_class, y.point_class);
    EXPECT_TRUE(x.registration_error.isApprox(y.registration_error, 1e-15));
  }
  for (std::size_t i = 0; i < a.intervals.size(); ++i) {
    const IntervalTruth &x = a.intervals[i], &y = b.intervals[i];
    EXPECT_EQ(x.from, y.from);
    EXPECT_EQ(x.to, y.to);
    EXPECT_EQ(x.days, y.days);
    EXPECT_DOUBLE_EQ(x.removed_m3, y.removed_m3);
    EXPECT_DOUBLE_EQ(x.added_m3, y.added_m3);
    EXPECT_DOUBLE_EQ(x.tau, y.tau);
    EXPECT_EQ(x.reference_changed, y.reference_changed);
    EXPECT_EQ(x.target_changed, y.target_changed);
  }
}

TEST(SceneFiles, RoundTripLasAndPly) {
  const Series s = smallSeries();
  for (const std::string ext : {"las", "ply"}) {
    test::TempDir dir;
    writeSeries(s, dir.path(), ext);
    EXPECT_EQ(test::readText(dir.file("manifest.csv")).rfind("date,path\n2021-03-02,2021-03-02." + ext + "\n", 0), 0u);
    // LAS stores 0.1 mm steps (0.087 mm at worst in 3D); the PLY doubles hold the float points exactly.
    expectSameSeries(s, readSeries(dir.path()), ext == "las" ? 1e-4 : 1e-6);
  }
}

TEST(SceneFiles, DamagedSeriesIsRefusedWithTheFileNamed) {
  const Series s = smallSeries();
  test::TempDir dir;
  writeSeries(s, dir.path());
  const std::string labels = dir.file("truth/2021-03-02_2021-03-16.reference.u8");
  std::filesystem::resize_file(labels, 10);
  try {
    readSeries(dir.path());
    FAIL() << "a truncated label file was accepted";
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), labels);
    EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos) << e.what();
  }
  test::TempDir empty;
  EXPECT_THROW(readSeries(empty.path()), FileError);
  std::ofstream(empty.file("truth.json")) << "{ not json";
  EXPECT_THROW(readSeries(empty.path()), FileError);
}

TEST(SceneFiles, ProgramWritesWhatTheLibraryGenerates) {
  test::TempDir dir;
  const auto r = test::runProgram(VOLCHANGE_MAKE_SCENE, {"--out", dir.path(), "--dates", "3", "--scale", "0.4",
                                                        "--spacing", "0.25", "--seed", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2021-03-16 > 2021-03-25"), std::string::npos) << r.out;
  expectSameSeries(smallSeries(), readSeries(dir.path()), 1e-4);

  EXPECT_EQ(test::runProgram(VOLCHANGE_MAKE_SCENE, {"--help"}).exit_code, 0);
  const auto bad = test::runProgram(VOLCHANGE_MAKE_SCENE, {"--out", dir.path(), "--dates", "9"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("dates"), std::string::npos) << bad.err;
  EXPECT_EQ(test::runProgram(VOLCHANGE_MAKE_SCENE, {"--out", dir.path(), "--frobnicate"}).exit_code, 2);
}

TEST(SceneFiles, CommittedSampleIsWhatItsCommandGenerates) {
  // sample_data/README.md: volchange-make-scene --out sample_data/demolition --spacing 0.3
  const std::string dir = test::sourcePath("sample_data/demolition");
  ASSERT_TRUE(std::filesystem::exists(dir + "/manifest.csv")) << dir;
  SceneOptions o;
  o.point_spacing = 0.3;
  expectSameSeries(generateDemolitionSeries(o), readSeries(dir), 1e-4);
}

TEST(SceneTransforms, DisplacementIsWithinItsBoundsAndInvertsExactly) {
  const Series s = smallSeries();
  PointCloud moved = s.dates[1].cloud;
  const SimilarityTransform t = randomDisplacement(7, 15.0, 5.0, 0.0, moved.bounds());
  EXPECT_GE(t.translation.norm(), 7.5);
  EXPECT_LE(t.translation.norm(), 15.0);
  EXPECT_GT(t.rotationDegrees(), 2.5);
  EXPECT_LT(t.rotationDegrees(), 5.0 * std::sqrt(3.0));
  EXPECT_EQ(t.scale, 1.0);
  applyTransform(t, moved);
  EXPECT_EQ(moved.shift, s.dates[1].cloud.shift);
  const Eigen::Matrix4d m = t.matrix();
  double worst = 0.0, worst_back = 0.0;
  PointCloud back = moved;
  applyTransform(t.inverse(), back);
  for (std::size_t i = 0; i < moved.size(); ++i) {
    const Eigen::Vector3d expected = (m * s.dates[1].cloud.global(i).homogeneous()).head<3>();
    worst = std::max(worst, (moved.global(i) - expected).norm());
    worst_back = std::max(worst_back, (back.global(i) - s.dates[1].cloud.global(i)).norm());
  }
  EXPECT_LT(worst, 1e-5);  // float local coordinates, UTM-sized matrix in double
  EXPECT_LT(worst_back, 1e-5);
  const SimilarityTransform scaled = randomDisplacement(8, 1.0, 1.0, 0.01, moved.bounds());
  EXPECT_GT(std::abs(scaled.scale - 1.0), 0.0049);
  EXPECT_LT(std::abs(scaled.scale - 1.0), 0.0101);
  EXPECT_TRUE((scaled.inverse().matrix() * scaled.matrix()).isIdentity(1e-9));
}

}  // namespace
}  // namespace volchange::scene
