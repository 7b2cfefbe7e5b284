// The volume stage on the synthetic demolition series (default artefacts: holes, noise, outliers,
// vegetation, registration residuals), fed with the voxels of the truth-labelled changed points: how
// close the volume stage alone comes to the analytic volumes, whatever the detector does.

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace volchange {
namespace {

TEST(VolumeOnDemolitionScene, TruthLabelledVoxelsGiveAnalyticVolumesWithin3Percent) {
  scene::SceneOptions options;
  const scene::Series series = scene::generateDemolitionSeries(options);
  ASSERT_FALSE(series.intervals.empty());
  for (const auto& t : series.intervals) {
    const PointCloud& ref = series.dates[t.from].cloud;
    const PointCloud& tgt = series.dates[t.to].cloud;
    const double leaf = 0.1;
    const ChangedVoxels voxels = voxelsOfChangedPoints(ref, t.reference_changed, tgt, t.target_changed, leaf);
    VolumeFromChangedVoxels volume;
    volume.setReferenceCloud(ref);
    volume.setTargetCloud(tgt);
    volume.setChangedVoxels(voxels);
    const auto s = volume.compute();
    std::printf("interval %d-%d: removed %.2f (truth %.2f, %+.2f%%) added %.2f (truth %.2f) grid %.2f, %d filled, "
                "%d left out, %.2f s\n",
                t.from, t.to, s.removed_m3, t.removed_m3, 100.0 * (s.removed_m3 - t.removed_m3) / t.removed_m3,
                s.added_m3, t.added_m3, s.grid_size, s.cells_filled, s.cells_left_out, s.seconds);
    if (t.removed_m3 > 0.0) {
      EXPECT_NEAR(s.removed_m3, t.removed_m3, 0.03 * t.removed_m3) << "interval " << t.from;
    }
    // Added volume is small beside the removed one: allow 3% of the interval's total change.
    EXPECT_NEAR(s.added_m3, t.added_m3, 0.03 * (t.removed_m3 + t.added_m3)) << "interval " << t.from;
  }
}

}  // namespace
}  // namespace volchange
