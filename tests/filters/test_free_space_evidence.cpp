// Missing data is not removal; change is found where the other date shows the space free; coarse
// changes are refined at finer depths; connected components drop isolated specks.

#include <volchange/filters/hierarchical_octree_comparator.h>

#include "synthetic_site.h"

#include <gtest/gtest.h>


using namespace volchange;
using volchange::test::LabelledCloud;
using volchange::test::SurfaceSampler;
using volchange::test::compare;

namespace {

/// A sphere-shaped hole (a spot dense matching failed on).
test::Mask holeAt(const Eigen::Vector3d& centre, double radius) {
  return [=](const Eigen::Vector3d& p) { return (p - centre).norm() < radius; };
}

test::Mask anyOf(std::vector<test::Mask> masks) {
  return [=](const Eigen::Vector3d& p) {
    for (const auto& m : masks)
      if (m(p)) return true;
    return false;
  };
}

std::size_t count(const std::vector<std::uint8_t>& flags) { return std::count(flags.begin(), flags.end(), 1); }

}  // namespace

TEST(FreeSpaceEvidence, HolesInOneDateAreNotChange) {
  // The building's south facade (y = 5) with a hole in its middle and one at its top edge, its roof
  // (z = 8) with a hole, and the ground with one: 2 m holes, every one larger than a finest voxel.
  const test::Mask holes = anyOf({holeAt({10, 5, 4}, 1.0), holeAt({8, 5, 8}, 1.0), holeAt({11, 11, 8}, 1.0),
                                  holeAt({30, 30, 0}, 1.0)});
  SurfaceSampler a(21, test::kSiteSpacing, test::kSiteNoise), b(22, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  test::addSite(a, reference);
  test::addSite(b, target, holes);
  std::size_t in_holes = 0;
  for (const auto& p : reference.cloud.points) in_holes += holes(p.cast<double>());
  ASSERT_GT(in_holes, 500u);
  for (int way = 0; way < 2; ++way) {  // holes in the target, then in the reference
    HierarchicalOctreeComparator comparator;
    const auto summary = way == 0 ? compare(comparator, reference.cloud, target.cloud)
                                  : compare(comparator, target.cloud, reference.cloud);
    EXPECT_LE(summary.reference_changed + summary.target_changed, in_holes / 50) << "way " << way;
    EXPECT_GT(summary.points_without_free_space_evidence, in_holes / 2) << "the holes were candidates: way " << way;
  }
}

TEST(FreeSpaceEvidence, ADemolishedTopStoreyIsChangeEvenWithHolesAround) {
  // The building loses its top 3 m: the reference's upper facades and roof are removed, the target sees
  // the slab at z = 5. The target also has holes elsewhere (not change).
  SurfaceSampler a(23, test::kSiteSpacing, test::kSiteNoise), b(24, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  a.rectangle(reference, {0, 0, 0}, {40, 0, 0}, {0, 40, 0}, 0, [](const Eigen::Vector3d& p) {
    return p.x() > 5 && p.x() < 15 && p.y() > 5 && p.y() < 15;
  });
  b.rectangle(target, {0, 0, 0}, {40, 0, 0}, {0, 40, 0}, 0, [](const Eigen::Vector3d& p) {
    return (p.x() > 5 && p.x() < 15 && p.y() > 5 && p.y() < 15) || (p - Eigen::Vector3d(30, 30, 0)).norm() < 1.0;
  });
  const auto upper = [](const Eigen::Vector3d& p) { return p.z() > 5.0 + 0.09; };
  LabelledCloud building_before;
  a.box(building_before, {5, 5, 0}, {15, 15, 8}, 0);
  for (std::size_t i = 0; i < building_before.cloud.size(); ++i)
    reference.append(building_before.cloud.points[i].cast<double>(), upper(building_before.cloud.points[i].cast<double>()));
  b.box(target, {5, 5, 0}, {15, 15, 5}, 0, [](const Eigen::Vector3d& p) { return p.z() > 4.9; });
  b.rectangle(target, {5, 5, 5}, {10, 0, 0}, {0, 10, 0}, 1);  // the slab, inside the old building
  HierarchicalOctreeComparator comparator;
  compare(comparator, reference.cloud, target.cloud);
  EXPECT_GE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 1; }), 0.95);
  EXPECT_LE(test::flaggedFraction(comparator.referenceChanged(), reference.label, [](auto l) { return l == 0; }), 0.01);
  EXPECT_GE(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 1; }), 0.9);
  EXPECT_LE(test::flaggedFraction(comparator.targetChanged(), target.label, [](auto l) { return l == 0; }), 0.01);
}

TEST(Hierarchy, ACoarseChangeIsRefinedAtFinerDepths) {
  // A 6 x 6 x 4 m block removed from the ground; leaf 0.5 m (depth 7 over the 64 m cube), coarse depth 4.
  SurfaceSampler a(25, test::kSiteSpacing, test::kSiteNoise), b(26, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  const Eigen::Vector3d lo(24, 24, 0), hi(30, 30, 4);
  const auto under = [&](const Eigen::Vector3d& p) { return p.x() > lo.x() && p.x() < hi.x() && p.y() > lo.y() && p.y() < hi.y(); };
  test::addSite(a, reference, under);
  a.box(reference, lo, hi, 1);
  test::addSite(b, target);
  HierarchicalOctreeComparator comparator;
  HierarchicalOctreeComparator::Options options;
  options.leaf_size = 0.5;
  options.coarse_depth = 4;
  const auto summary = compare(comparator, reference.cloud, target.cloud, options);
  ASSERT_EQ(summary.coarse_depth, 4);
  ASSERT_GT(summary.depth, summary.coarse_depth + 1);
  double previous_volume = 1e300;
  for (int d = summary.coarse_depth; d <= summary.depth; ++d) {
    const ChangedVoxels& voxels = comparator.changedVoxels(d);
    ASSERT_FALSE(voxels.empty()) << "depth " << d;
    double volume = 0.0;
    for (const ChangedVoxel& v : voxels) volume += v.size * v.size * v.size;
    EXPECT_LT(volume, previous_volume) << "depth " << d << " covers no less than its parent depth";
    previous_volume = volume;
    // Still covering the change: most removed points lie in a voxel changed at this depth.
    std::size_t covered = 0, changed = 0;
    for (std::size_t i = 0; i < reference.cloud.size(); ++i) {
      if (reference.label[i] != 1) continue;
      ++changed;
      const Eigen::Vector3d p = reference.cloud.points[i].cast<double>();
      for (const ChangedVoxel& v : voxels)
        if (((p - v.center).cwiseAbs().array() <= v.size / 2).all()) {
          ++covered;
          break;
        }
    }
    EXPECT_GE(static_cast<double>(covered) / changed, 0.9) << "depth " << d;
  }
  EXPECT_LT(previous_volume, 0.5 * summary.depths.front().nodes_changed * std::pow(summary.depths.front().leaf_size, 3));
}

TEST(Components, AnIsolatedSpeckIsDropped) {
  // The target gains a 12-point speck floating 2 m over open ground: a change of one voxel.
  SurfaceSampler a(27, test::kSiteSpacing, test::kSiteNoise), b(28, test::kSiteSpacing, test::kSiteNoise);
  LabelledCloud reference, target;
  test::addSite(a, reference);
  test::addSite(b, target);
  b.ball(target, {30, 10, 2.0}, 0.08, 12, 1);
  // The outlier rule alone drops it (points alone in free space are never change): the component
  // filter is tested with the rule off.
  HierarchicalOctreeComparator::Options options;
  options.min_component = 1;
  options.min_component_extent = 0.0;
  HierarchicalOctreeComparator outliers_rule;
  compare(outliers_rule, reference.cloud, target.cloud, options);
  EXPECT_EQ(count(outliers_rule.targetChanged()), 0u) << "a floating speck is an outlier, not change";
  options.disabled_rules = static_cast<unsigned>(HierarchicalOctreeComparator::PointRule::Outliers);
  HierarchicalOctreeComparator keep_all;
  compare(keep_all, reference.cloud, target.cloud, options);
  EXPECT_GE(test::flaggedFraction(keep_all.targetChanged(), target.label, [](auto l) { return l == 1; }), 0.9)
      << "without the outlier rule and the component filter the speck is a change";
  options.min_component = 9;
  HierarchicalOctreeComparator filtered;
  const auto summary = compare(filtered, reference.cloud, target.cloud, options);
  EXPECT_EQ(count(filtered.targetChanged()), 0u);
  EXPECT_EQ(summary.finest_changed_voxels, 0u);
  EXPECT_GE(summary.components_dropped, 1u);
  // The extent test alone drops it too: a component spanning one 0.625 m voxel is under 1.5 m.
  options.min_component = 1;
  options.min_component_extent = 1.5;
  HierarchicalOctreeComparator narrow;
  const auto narrow_summary = compare(narrow, reference.cloud, target.cloud, options);
  EXPECT_EQ(count(narrow.targetChanged()), 0u);
  EXPECT_GE(narrow_summary.components_dropped, 1u);
}
