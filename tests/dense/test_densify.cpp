// volchange::dense::densify on a rendered scene with exact geometry: accuracy and completeness against
// the true surface, with and without tie points; the depth cache, thread-count independence, errors.

#include "rendered_model.h"

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/dense/densify.h>
#include <volchange/dense/synthetic_dense_accuracy.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <filesystem>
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

TEST(Densify, TiePointModelIsAccurateAndComplete) {
  const RenderedModel& m = model();
  TempDir out;
  dense::DensifyOptions options;
  const auto summary = dense::densify(m.sparse, m.images, out.file("dense.ply"), options);
  EXPECT_EQ(summary.images_used, 12) << summary.FullReport();
  const PointCloud cloud = readCloud(out.file("dense.ply"));
  ASSERT_EQ(cloud.size(), summary.points);
  for (const char* f : {"nx", "ny", "nz", "red", "green", "blue", "scalar_views"}) EXPECT_NE(cloud.field(f), nullptr) << f;
  EXPECT_TRUE(cloud.source.double_coordinates);
  const double gsd = gsdOf(m);
  const auto truth = dense::visibleSurfaceSamples(m.scene, m.cameras, 6, 3);
  const auto a = dense::measureDenseAccuracy(cloud, m.scene, truth, 2.0 * gsd);
  std::cout << summary.BriefReport() << "\nGSD " << gsd << ": median " << a.median_distance / gsd << " GSD, p90 "
            << a.p90_distance / gsd << " GSD, completeness " << a.completeness << " of " << a.truth_samples << "\n";
  EXPECT_LE(a.median_distance, 0.5 * gsd);
  EXPECT_GE(a.completeness, 0.90);
}

}  // namespace
}  // namespace volchange::test
