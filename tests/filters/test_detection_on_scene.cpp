// Accuracy on the synthetic demolition series (every artefact on: holes, noise, outliers, moving
// vegetation, registration residuals, UTM coordinates), scaled down to keep the suite quick.

#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

#include <iostream>

using namespace volchange;

namespace {

/// Every consecutive pair of the series scored per point over both clouds.
void expectEveryPairMeetsTheTarget(const scene::SceneOptions& scene_options) {
  const scene::Series series = scene::generateDemolitionSeries(scene_options);
  ASSERT_GE(series.intervals.size(), 1u);
  for (const scene::IntervalTruth& truth : series.intervals) {
    const PointCloud& reference = series.dates[static_cast<std::size_t>(truth.from)].cloud;
    const PointCloud& target = series.dates[static_cast<std::size_t>(truth.to)].cloud;
    HierarchicalOctreeComparator comparator;
    comparator.setReferenceCloud(reference);
    comparator.setTargetCloud(target);
    const auto summary = comparator.compute();
    ChangeAccuracy accuracy;
    accuracy.add(comparator.referenceChanged(), truth.reference_changed);
    accuracy.add(comparator.targetChanged(), truth.target_changed);
    std::cout << "pair " << truth.from << "->" << truth.to << ": " << accuracy.report() << "\n" << summary.BriefReport() << "\n";
    EXPECT_GE(accuracy.precision(), 0.97) << "pair " << truth.from << "->" << truth.to;
    EXPECT_GE(accuracy.f1(), 0.95) << "pair " << truth.from << "->" << truth.to;
  }
}

}  // namespace

// The benchmark series of issue 3 (the generator's defaults: 0.15 m spacing).
TEST(DetectionOnScene, EveryConsecutivePairMeetsPrecisionAndF1) { expectEveryPairMeetsTheTarget({}); }

// A coarser spacing, where a sphere of the surface distance cuts only a few points of the other date's
// surface (the foot of a wall over sparse ground): measured 2026-12-13 (session 7) P 0.980/0.990/0.986,
// F1 0.960/0.969/0.972 (session 6: F1 0.954/0.966/0.971; session 3: 0.943 on pair 0->1).
TEST(DetectionOnScene, EveryConsecutivePairMeetsPrecisionAndF1AtAQuarterMetreSpacing) {
  scene::SceneOptions scene_options;
  scene_options.point_spacing = 0.25;
  expectEveryPairMeetsTheTarget(scene_options);
}

// Twice the benchmark's density (UAV surveys at a few centimetres): the finest voxel shrinks with the
// spacing (0.64 m) while occlusion holes in the crowns stay metres wide. Measured 2026-12-14 (session
// 7), first pair, seeds 1/2/3: P 0.977/0.983/0.973, F1 0.964/0.975/0.975 (before the crown-hole rule of
// PointVerdict::movingClutter: P 0.9695/0.9790/0.9694).
TEST(DetectionOnScene, TheFirstPairMeetsPrecisionAndF1AtTwiceTheDensity) {
  scene::SceneOptions scene_options;
  scene_options.point_spacing = 0.075;
  scene_options.dates = 2;
  expectEveryPairMeetsTheTarget(scene_options);
}
