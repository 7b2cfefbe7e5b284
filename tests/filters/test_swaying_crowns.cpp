// Vegetation that moves is no change: from the air a tree's crown is a rough cap of a few points that the
// wind sways by decimetres between the dates. Its standing off the other date's cap is not a surface
// displaced (PointRule::CrownCap), while the buildings razed beside it are still found.
#include <volchange/filters/change_accuracy.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/scene/family_scene.h>

#include <gtest/gtest.h>

#include <cstdio>

using namespace volchange;

namespace {

struct Crowns {
  ChangeAccuracy accuracy;
  std::size_t vegetation = 0, vegetation_flagged = 0;
};

Crowns detect(scene::Family family, std::uint32_t seed, bool no_change, unsigned disabled_rules) {
  scene::FamilyOptions o;
  o.seed = seed;
  o.no_change = no_change;
  const scene::Series pair = scene::generateFamilyPair(family, o);
  HierarchicalOctreeComparator::Options options;
  options.disabled_rules = disabled_rules;
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options);
  comparator.setReferenceCloud(pair.dates[0].cloud);
  comparator.setTargetCloud(pair.dates[1].cloud);
  comparator.compute();
  Crowns c;
  const auto& t = pair.intervals[0];
  c.accuracy.add(comparator.referenceChanged(), t.reference_changed);
  c.accuracy.add(comparator.targetChanged(), t.target_changed);
  for (int d = 0; d < 2; ++d) {
    const auto& flags = d == 0 ? comparator.referenceChanged() : comparator.targetChanged();
    const auto& classes = pair.dates[static_cast<std::size_t>(d)].point_class;
    for (std::size_t i = 0; i < flags.size(); ++i)
      if (static_cast<scene::PointClass>(classes[i]) == scene::PointClass::Vegetation)
        ++c.vegetation, c.vegetation_flagged += flags[i];
  }
  std::printf("%s seed %u%s%s: %s; vegetation flagged %zu of %zu\n", scene::familyName(family), seed,
              no_change ? " (control)" : "", disabled_rules ? " (crown cap off)" : "", c.accuracy.report().c_str(),
              c.vegetation_flagged, c.vegetation);
  return c;
}

}  // namespace

TEST(SwayingCrowns, SwayedCrownsOnSparseLidarAreNoChangeAndRazedBuildingsStillAre) {
  const unsigned crown_cap_off = static_cast<unsigned>(HierarchicalOctreeComparator::PointRule::CrownCap);
  const Crowns on = detect(scene::Family::AirborneLidar, 2, false, 0);
  const Crowns off = detect(scene::Family::AirborneLidar, 2, false, crown_cap_off);
  ASSERT_GT(on.vegetation, 1000u);
  // Measured: 66 of 6,122 crown and trunk points flagged, precision 0.9736, recall 0.9251; with the rule off
  // (as before it) 133, precision 0.9641, the same recall.
  EXPECT_LT(on.vegetation_flagged, 100u);
  EXPECT_LT(2 * on.vegetation_flagged, off.vegetation_flagged);
  EXPECT_GE(on.accuracy.recall(), off.accuracy.recall() - 0.002);
  EXPECT_GT(on.accuracy.precision(), off.accuracy.precision());
}
