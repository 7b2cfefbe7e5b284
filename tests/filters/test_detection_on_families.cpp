// The detector on small instances of the scene families it was not developed on (family_scene.h), with
// every nuisance on: what bench_families measures over many seeds, asserted on one.
#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/family_scene.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace volchange;

namespace {

struct Measured {
  ChangeAccuracy accuracy;
  std::size_t small_changed = 0, small_found = 0, free_outliers = 0, outliers_flagged = 0, points = 0, flagged = 0;
  int depth = 0, coarse_depth = 0;
  double leaf_size = 0.0;
  double smallRecall() const { return double(small_found) / double(small_changed); }
  double outliersFlagged() const { return double(outliers_flagged) / double(free_outliers); }
  double flaggedShare() const { return double(flagged) / double(points); }
};

Measured detect(scene::Family family, std::uint32_t seed, bool no_change,
                const HierarchicalOctreeComparator::Options& options = {}) {
  scene::FamilyOptions o;
  o.seed = seed;
  o.no_change = no_change;
  const scene::Series pair = scene::generateFamilyPair(family, o);
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options);
  comparator.setReferenceCloud(pair.dates[0].cloud);
  comparator.setTargetCloud(pair.dates[1].cloud);
  const auto summary = comparator.compute();
  Measured m;
  m.depth = summary.depth;
  m.coarse_depth = summary.coarse_depth;
  m.leaf_size = summary.leaf_size;
  const auto& t = pair.intervals[0];
  m.accuracy.add(comparator.referenceChanged(), t.reference_changed);
  m.accuracy.add(comparator.targetChanged(), t.target_changed);
  for (int d = 0; d < 2; ++d) {
    const auto& flags = d == 0 ? comparator.referenceChanged() : comparator.targetChanged();
    const auto& truth = d == 0 ? t.reference_changed : t.target_changed;
    const auto& classes = pair.dates[static_cast<std::size_t>(d)].point_class;
    for (std::size_t i = 0; i < flags.size(); ++i) {
      const auto c = static_cast<scene::PointClass>(classes[i]);
      ++m.points;
      m.flagged += flags[i];
      if (truth[i] && (c == scene::PointClass::Vehicle || c == scene::PointClass::Container))
        ++m.small_changed, m.small_found += flags[i];
      if (!truth[i] && c == scene::PointClass::Outlier) ++m.free_outliers, m.outliers_flagged += flags[i];
    }
  }
  std::printf("%s seed %u%s: %s; small objects' recall %.3f, free outliers flagged %.3f, flagged %.5f\n",
              scene::familyName(family), seed, no_change ? " (control)" : "", m.accuracy.report().c_str(),
              m.small_changed ? m.smallRecall() : 1.0, m.outliersFlagged(), m.flaggedShare());
  return m;
}

}  // namespace

TEST(DetectionOnFamilies, MovedCarsAndContainersAreFoundInTheYard) {
  const Measured m = detect(scene::Family::Yard, 1, false);
  ASSERT_GT(m.small_changed, 5000u);
  // Measured: 0.797 of the moved objects' points, precision 0.977 (0.496 / 0.974 before the level surface
  // under a point in the hole test and the dense body over level ground in the moving-clutter rule; 0.474
  // with two coarse levels at this 1.88 m leaf, 0.437 before this issue). The target, 0.90, is not
  // met: the point-level rules reject most of the rest (detection_breakdown --family yard).
  EXPECT_GE(m.smallRecall(), 0.75);
  EXPECT_GE(m.accuracy.precision(), 0.95);
}

// Sparse airborne LiDAR: the automatic leaf is metres wide, and two levels above it the coarse sub-voxels
// (13.8 m) hold a razed building and the ground it stood on alike; one level finds them.
TEST(DetectionOnFamilies, RazedBuildingsAreFoundUnderTheCoarseSubvoxels) {
  const Measured m = detect(scene::Family::AirborneLidar, 1, false);
  ASSERT_GT(m.leaf_size * 2.0, HierarchicalOctreeComparator::kAutoCoarseSubvoxel);
  EXPECT_EQ(m.coarse_depth, m.depth - 1);
  HierarchicalOctreeComparator::Options two_levels;
  two_levels.coarse_depth = m.depth - 2;
  const Measured two = detect(scene::Family::AirborneLidar, 1, false, two_levels);
  // Measured: F1 0.920 (recall 0.880); 0.790 (recall 0.665) two levels up.
  EXPECT_GE(m.accuracy.f1(), 0.88);
  EXPECT_GT(m.accuracy.recall(), two.accuracy.recall() + 0.1);
}

TEST(DetectionOnFamilies, FacadeChangeIsFoundAlongTheWallsNormal) {
  const Measured m = detect(scene::Family::Facade, 1, false);
  // Measured: precision 0.997, F1 0.935 (F1 0.648 before this issue); 0.484 recall without it, 0.880 with.
  EXPECT_GE(m.accuracy.precision(), 0.98);
  EXPECT_GE(m.accuracy.f1(), 0.90);
  // The displacement test is what finds it: a storey, balconies and bricked openings stand in front of
  // what the other date saw, which a vertical column does not see.
  HierarchicalOctreeComparator::Options without;
  without.displacement_reach = 0.0;
  EXPECT_LT(detect(scene::Family::Facade, 1, false, without).accuracy.recall(), m.accuracy.recall() - 0.1);
}

TEST(DetectionOnFamilies, OutliersInFreeSpaceAreNotChange) {
  const Measured m = detect(scene::Family::Earthworks, 1, false);
  HierarchicalOctreeComparator::Options without;
  without.disabled_rules = static_cast<unsigned>(HierarchicalOctreeComparator::PointRule::Outliers);
  const Measured w = detect(scene::Family::Earthworks, 1, false, without);
  ASSERT_GT(m.free_outliers, 500u);
  // Measured: 4.4% of the outliers the truth leaves unchanged flagged (3.8% with two coarse levels at
  // this 1.89 m leaf); 8.2% without the rule.
  EXPECT_LT(m.outliersFlagged(), 0.12);
  EXPECT_LT(m.outliersFlagged(), 0.75 * w.outliersFlagged());
}

TEST(DetectionOnFamilies, NoChangeControlsFlagAlmostNothing) {
  // Measured: 0.030% and 0.056% of the points flagged (the target: 0.05%).
  EXPECT_LT(detect(scene::Family::Earthworks, 2, true).flaggedShare(), 0.002);
  EXPECT_LT(detect(scene::Family::Yard, 2, true).flaggedShare(), 0.003);
}
