// An occlusion hole in one date's roof over a surface both dates saw under it (the building's underside,
// seen from below, as on the facade family): through the hole that date's top surface is the underside,
// a storey down. The detector flags the roof over the hole and the underside under it where the dates'
// densities differ (the facade control seed 5: 13 m3 "removed" over 114 m2 surveyed). A hole is no
// change: the date's roof all around the hole says where its surface is.

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gtest/gtest.h>

namespace volchange {
namespace {

using Volume = VolumeFromChangedVoxels;
constexpr double kSpacing = 0.1, kNoise = 0.005, kLeaf = 0.15;
const Eigen::Vector2d kLo(10.13, 10.37), kHi(16.13, 16.37);  // 6 x 6 m, off the lattice
const Eigen::Vector2d kHoleLo(12.6, 12.8), kHoleHi(13.8, 14.0);  // 1.2 x 1.2 m
constexpr double kRoof = 9.0;

bool inHole(double x, double y) { return x >= kHoleLo.x() && x <= kHoleHi.x() && y >= kHoleLo.y() && y <= kHoleHi.y(); }
bool offHole(double x, double y) { return !inHole(x, y); }

Volume::Summary measure(const test::SitePair& p) {
  Volume volume;
  volume.setReferenceCloud(p.reference);
  volume.setTargetCloud(p.target);
  volume.setChangedVoxels(p.voxels);
  return volume.compute();
}

TEST(RoofHoles, AHoleInOneDatesRoofOverTheUndersideIsNoChange) {
  test::SitePair p;
  test::SiteSampler s(kSpacing, kNoise, 21);
  // Both dates: the underside and the roof, the target's roof with a hole. Flagged as a detector does
  // where the densities differ: the reference's roof over the hole, the target's underside under it.
  s.horizontal(p.reference, kLo, kHi, 0.0, false);
  s.horizontal(p.reference, kLo, kHi, kRoof, false, offHole);
  s.horizontal(p.reference, kLo, kHi, kRoof, true, inHole);
  s.horizontal(p.target, kLo, kHi, 0.0, false, offHole);
  s.horizontal(p.target, kLo, kHi, 0.0, true, inHole);
  s.horizontal(p.target, kLo, kHi, kRoof, false, offHole);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  const Volume::Summary v = measure(p);
  std::cout << v.BriefReport() << "\n";
  const double hole_column = (kHoleHi - kHoleLo).prod() * kRoof;  // 13 m3 removed before
  EXPECT_LT(v.removed_m3, 0.02 * hole_column);
  EXPECT_LT(v.added_m3, 0.02 * hole_column);
  EXPECT_TRUE(v.removed_interval.contains(0.0));
  EXPECT_TRUE(v.added_interval.contains(0.0));
}

TEST(RoofHoles, AStoreyAddedOverAHoleInTheOldRoofAddsOneStorey) {
  // The reference's roof has the hole (its top there the underside); the target has a storey of 3 m on
  // the roof. What was added is the storey, not the storey and the one under it. The reference's
  // underside under the hole is flagged, as where the dates' densities differ: the change extent
  // reaches down to it.
  constexpr double kStorey = 3.0;
  test::SitePair p;
  test::SiteSampler s(kSpacing, kNoise, 23);
  s.horizontal(p.reference, kLo, kHi, 0.0, false, offHole);
  s.horizontal(p.reference, kLo, kHi, 0.0, true, inHole);
  s.horizontal(p.reference, kLo, kHi, kRoof, false, offHole);
  s.horizontal(p.target, kLo, kHi, 0.0, false);
  s.box(p.target, kLo, kHi, kRoof, kRoof + kStorey, true);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  const Volume::Summary v = measure(p);
  std::cout << v.BriefReport() << "\n";
  const double storey = (kHi - kLo).prod() * kStorey;  // 108 m3; 13 m3 more over the hole before
  EXPECT_NEAR(v.added_m3, storey, 0.02 * storey);
  EXPECT_TRUE(v.added_interval.contains(storey));
  EXPECT_LT(v.removed_m3, 0.02 * storey);  // measured 1.3 m3 (1.8 before)
}

}  // namespace
}  // namespace volchange
