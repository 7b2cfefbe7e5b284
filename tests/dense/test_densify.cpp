// volchange::dense::densify on a rendered scene with exact geometry: accuracy and completeness against
// the true surface, with and without tie points; the depth cache, thread-count independence, errors.

#include "rendered_model.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/dense/densify.h>
#include <volchange/dense/synthetic_dense_accuracy.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <fstream>

namespace fs = std::filesystem;

namespace volchange::test {
namespace {

// 320 x 240 images of the 12-camera block: a scene the whole suite affords (seconds).
const RenderedModel& model() {
  static TempDir dir;
  static const RenderedModel m = [] {
    registration::SyntheticBlockOptions flight;
    flight.width = 320;
    flight.height = 240;
    flight.focal_px = 280.0;
    return renderModel(dir.path(), flight);
  }();
  return m;
}

double gsdOf(const RenderedModel& m) { return registration::syntheticGsd(m.flight); }

bool sameBytes(const std::string& a, const std::string& b) { return readText(a) == readText(b); }

// The tie-point model densified at the images' size, once, with its depth cache: shared by the tests.
struct FirstRun {
  TempDir dir;
  dense::DensifyOptions options;
  dense::DensifySummary summary;
  std::string ply;
};
const FirstRun& firstRun() {
  static FirstRun* run = [] {
    auto* r = new FirstRun;
    r->ply = r->dir.file("dense.ply");
    r->summary = dense::densify(model().sparse, model().images, r->ply, r->options);
    return r;
  }();
  return *run;
}

TEST(Densify, TiePointModelIsAccurateAndComplete) {
  const RenderedModel& m = model();
  const FirstRun& run = firstRun();
  const auto& summary = run.summary;
  EXPECT_EQ(summary.images_used, 12) << summary.FullReport();
  EXPECT_EQ(summary.depth_maps_computed, 12);
  const PointCloud cloud = readCloud(run.ply);
  ASSERT_EQ(cloud.size(), summary.points);
  for (const char* f : {"nx", "ny", "nz", "red", "green", "blue", "scalar_views"}) ASSERT_NE(cloud.field(f), nullptr) << f;
  EXPECT_TRUE(cloud.source.double_coordinates);
  for (double v : cloud.field("scalar_views")->values) ASSERT_GE(v, run.options.min_views);
  const double gsd = gsdOf(m);
  const auto truth = dense::visibleSurfaceSamples(m.scene, m.cameras, 6, 3);
  const auto a = dense::measureDenseAccuracy(cloud, m.scene, truth, 2.0 * gsd);
  std::cout << summary.FullReport() << "GSD " << gsd << ": median " << a.median_distance / gsd << " GSD, p90 "
            << a.p90_distance / gsd << " GSD, completeness " << a.completeness << " of " << a.truth_samples << "\n";
  EXPECT_LE(a.median_distance, 0.5 * gsd);
  EXPECT_GE(a.completeness, 0.90);
  // The normals face the cameras and lie along the true surface's: mostly +z on the ground.
  std::size_t ground = 0, up = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d X = cloud.global(i);
    const bool near_box = std::abs(X.x()) < 14 && std::abs(X.y()) < 8;  // the building, with a margin
    const bool near_crate = X.x() > 8 && X.x() < 16 && X.y() > 10 && X.y() < 17;
    if (std::abs(X.z()) > 0.05 || near_box || near_crate) continue;  // open ground
    ++ground;
    up += cloud.field("nz")->values[i] > 0.9 ? 1 : 0;
  }
  ASSERT_GT(ground, 1000u);
  EXPECT_GT(static_cast<double>(up) / ground, 0.8);
}

TEST(Densify, RerunReadsTheDepthCacheAndWritesTheSameCloud) {
  const FirstRun& run = firstRun();
  TempDir out;
  dense::DensifyOptions options = run.options;
  options.depth_cache_dir = run.dir.file("depth");
  const auto again = dense::densify(model().sparse, model().images, out.file("again.ply"), options);
  EXPECT_EQ(again.depth_maps_from_cache, 12);
  EXPECT_EQ(again.depth_maps_computed, 0);
  EXPECT_TRUE(sameBytes(run.ply, out.file("again.ply")));
}

// The cameras alone (points3D.txt empty), at half the size: depth ranges and neighbours from the frusta.
// Then the same on one thread without the cache (the same bytes), and a rerun after one image changed.
TEST(Densify, PosesOnlyModelAtHalfSize) {
  const RenderedModel& m = model();
  TempDir images, out;  // a copy of the images, one of which is changed below
  for (const auto& e : fs::directory_iterator(m.images)) fs::copy_file(e.path(), images.file(e.path().filename().string()));
  dense::DensifyOptions options;
  options.max_image_size = 160;
  const auto summary = dense::densify(m.sparse_poses, images.path(), out.file("dense.ply"), options);
  EXPECT_EQ(summary.images_used, 12) << summary.FullReport();
  const double gsd = 2.0 * gsdOf(m);  // at the resampled size
  const PointCloud cloud = readCloud(out.file("dense.ply"));
  const auto a = dense::measureDenseAccuracy(cloud, m.scene, dense::visibleSurfaceSamples(m.scene, m.cameras, 6, 3), 2.0 * gsd);
  std::cout << summary.BriefReport() << "\nposes only, GSD " << gsd << ": median " << a.median_distance / gsd
            << " GSD, completeness " << a.completeness << "\n";
  EXPECT_LE(a.median_distance, 0.5 * gsd);
  EXPECT_GE(a.completeness, 0.85);

  dense::DensifyOptions one_thread = options;
  one_thread.threads = 1;
  one_thread.use_depth_cache = false;
  const auto one = dense::densify(m.sparse_poses, images.path(), out.file("one_thread.ply"), one_thread);
  EXPECT_EQ(one.depth_maps_computed, 12);
  EXPECT_TRUE(sameBytes(out.file("dense.ply"), out.file("one_thread.ply")));
  EXPECT_FALSE(fs::exists(out.file("one_thread.ply.depth-tmp")));

  // A changed image: its depth map and those of the images it is a source of are redone, no other.
  const std::string changed = "img_05.png";
  int expected = 1;
  for (const auto& im : summary.images)
    for (const auto& s : im.source_views) expected += s == changed ? 1 : 0;
  fs::last_write_time(images.file(changed), fs::last_write_time(images.file(changed)) + std::chrono::hours(1));
  const auto after = dense::densify(m.sparse_poses, images.path(), out.file("dense.ply"), options);
  EXPECT_EQ(after.depth_maps_computed, expected);
  EXPECT_EQ(after.depth_maps_from_cache, 12 - expected);
  EXPECT_TRUE(sameBytes(out.file("dense.ply"), out.file("one_thread.ply")));
}

// Every depth map and the cloud are the same bytes on 1, 2 and 3 threads (3: more workers than this
// machine's cores, so the rows' chunks go to the threads in another interleaving), whatever the machine's
// core count (the default, 0, would compare 1 with 1 on one core). The tie-point model at half size.
TEST(Densify, DepthMapsAndCloudAreTheSameBytesOnOneTwoAndThreeThreads) {
  const RenderedModel& m = model();
  TempDir out;
  std::vector<std::string> depth_files;
  for (int threads : {1, 2, 3}) {
    dense::DensifyOptions options;
    options.max_image_size = 160;
    options.threads = threads;
    const std::string tag = std::to_string(threads);
    options.depth_cache_dir = out.file("depth" + tag);
    const auto s = dense::densify(m.sparse, m.images, out.file("dense" + tag + ".ply"), options);
    ASSERT_EQ(s.depth_maps_computed, 12) << s.FullReport();
    if (threads == 1) {
      for (const auto& e : fs::directory_iterator(options.depth_cache_dir)) depth_files.push_back(e.path().filename().string());
      ASSERT_EQ(depth_files.size(), 12u);
      continue;
    }
    EXPECT_TRUE(sameBytes(out.file("dense1.ply"), out.file("dense" + tag + ".ply"))) << threads << " threads";
    for (const auto& f : depth_files)
      EXPECT_TRUE(sameBytes(out.file("depth1/" + f), options.depth_cache_dir + "/" + f)) << f << ", " << threads << " threads";
  }
}

TEST(Densify, MissingImageIsAnErrorAndNothingIsWritten) {
  const RenderedModel& m = model();
  TempDir images, out;
  for (const auto& e : fs::directory_iterator(m.images))
    if (e.path().filename() != "img_07.png") fs::copy_file(e.path(), images.file(e.path().filename().string()));
  try {
    dense::densify(m.sparse, images.path(), out.file("dense.ply"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("img_07.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out.file("dense.ply")));
}

TEST(Densify, BadModelNamesFileAndLine) {
  const RenderedModel& m = model();
  TempDir sparse, out;
  fs::copy_file(m.sparse + "/images.txt", sparse.file("images.txt"));
  std::ofstream(sparse.file("cameras.txt")) << "# a comment\n1 PINHOLE 320 240 280\n";
  try {
    dense::densify(sparse.path(), m.images, out.file("dense.ply"));
    FAIL() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("cameras.txt: line 2"), std::string::npos) << e.what();
  }
  std::ofstream(sparse.file("cameras.txt")) << readText(m.sparse + "/cameras.txt");
  std::ofstream(sparse.file("points3D.txt")) << "1 2.0 3.0\n";
  EXPECT_THROW(dense::densify(sparse.path(), m.images, out.file("dense.ply")), FileError);
  EXPECT_FALSE(fs::exists(out.file("dense.ply")));
  dense::DensifyOptions bad;
  bad.best_k_views = 9;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("best_k_views"), std::string::npos);
  EXPECT_THROW(dense::densify(m.sparse, m.images, out.file("dense.ply"), bad), Error);
  bad = dense::DensifyOptions();
  bad.ncc_max_window_scale = 3;  // the window's scale doubles: a power of two
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("ncc_max_window_scale"), std::string::npos);
  bad = dense::DensifyOptions();
  bad.ncc_max_self_similarity = 0.0;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_NE(error.find("ncc_max_self_similarity"), std::string::npos);
}

TEST(Densify, CommandLine) {
  const RenderedModel& m = model();
  TempDir out;
  const auto r = runVolchange({"densify", m.sparse, m.images, "-o", out.file("d.ply"), "--max-image-size", "96", "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("points"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out.file("d.ply")));
  EXPECT_TRUE(fs::is_directory(out.file("depth")));
  const auto missing = runVolchange({"densify", m.sparse, m.images});
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  const auto bad = runVolchange({"densify", m.sparse, out.file("nowhere"), "-o", out.file("x.ply")});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("nowhere"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace volchange::test
