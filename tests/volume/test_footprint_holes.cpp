// The holes of the change's footprint (filters/src/enclosed_cells.h): where one date saw nothing of a
// surface that went, the detector flags nothing there, yet the change all around says it went.

#include "synthetic_site.h"

#include "enclosed_cells.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

namespace volchange {
namespace {

using test::SiteSampler;

constexpr double kSpacing = 0.15;
constexpr double kNoise = 0.02;
constexpr double kLeaf = 0.1;

bool inside(double x, double y, const Eigen::Vector2d& min, const Eigen::Vector2d& max) {
  return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y();
}

struct Site {
  explicit Site(double spacing = kSpacing) : sampler(spacing, kNoise, 5) {}
  PointCloud reference, target;
  SiteSampler sampler;
  VolumeFromChangedVoxels::Summary measure() {
    VolumeFromChangedVoxels volume;
    volume.setReferenceCloud(reference);
    volume.setTargetCloud(target);
    volume.setChangedVoxels(voxelsOfChangedPoints(reference, sampler.changedOf(reference), target,
                                                  sampler.changedOf(target), kLeaf));
    const VolumeFromChangedVoxels::Summary s = volume.compute();
    std::cout << s.FullReport();
    return s;
  }
};

// A 10 x 8 x 6 m block on flat ground, gone in the target. The block's walls, and the stand-in for
// whatever stays inside, are given per test.
const Eigen::Vector2d kMin(7.13, 9.37), kMax(17.13, 17.37);
constexpr double kHeight = 6.0;

void groundAndWalls(Site& s) {
  s.sampler.horizontal(s.reference, {0, 0}, {30, 30}, 0.0, false, [](double x, double y) { return !inside(x, y, kMin, kMax); });
  s.sampler.horizontal(s.target, {0, 0}, {30, 30}, 0.0, false, [](double x, double y) { return !inside(x, y, kMin, kMax); });
  const Eigen::Vector2d corners[4] = {kMin, {kMax.x(), kMin.y()}, kMax, {kMin.x(), kMax.y()}};
  for (int i = 0; i < 4; ++i) s.sampler.wall(s.reference, corners[i], corners[(i + 1) % 4], 0.0, kHeight, true);
}

/// The block's old roof in the reference and the cleared ground in the target, both but over an inner
/// rectangle that each test fills its own way.
void roofAndClearedGroundBut(Site& s, const Eigen::Vector2d& inner_min, const Eigen::Vector2d& inner_max) {
  auto outside_inner = [&](double x, double y) { return !inside(x, y, inner_min, inner_max); };
  s.sampler.horizontal(s.reference, kMin, kMax, kHeight, true, outside_inner);
  s.sampler.horizontal(s.target, kMin, kMax, 0.0, true, outside_inner);
}

}  // namespace

TEST(EnclosedCells, FindsTheClosedHolesOnlyUpToTheirWidth) {
  // A ring of cells 0..9 x 0..9 around a 3 x 2 hole (3..5, 4..5) and a 1-cell hole at (8, 1); a bay
  // open to the outside at x = 0, y = 7 is not a hole.
  std::vector<std::pair<int, int>> cells;  // (iy, ix)
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 10; ++ix) {
      const bool hole = (ix >= 3 && ix <= 5 && iy >= 4 && iy <= 5) || (ix == 8 && iy == 1);
      const bool bay = iy == 7 && ix <= 2;
      if (!hole && !bay) cells.emplace_back(iy, ix);
    }
  std::vector<std::pair<int, int>> expected = {{1, 8}};
  for (int iy = 4; iy <= 5; ++iy)
    for (int ix = 3; ix <= 5; ++ix) expected.emplace_back(iy, ix);
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(detail::enclosedCells(cells, 3), expected);
  // Narrower than the 3-cell hole: only the single cell is one.
  EXPECT_EQ(detail::enclosedCells(cells, 2), (std::vector<std::pair<int, int>>{{1, 8}}));
  std::reverse(cells.begin(), cells.end());
  EXPECT_EQ(detail::enclosedCells(cells, 3), expected) << "whatever the order of the cells";
}

// The reference saw the old roof with a 2 x 2 m occlusion hole, and the target's ground under that hole
// is not flagged (nothing of the reference says the space above it was solid): the footprint of the
// change has a hole there. The block's whole volume still went: 480 m3, not 456.
namespace {
VolumeFromChangedVoxels::Summary aBlockWithAHoleInItsOldRoof(double spacing, double hole_side) {
  Site s(spacing);
  groundAndWalls(s);
  const Eigen::Vector2d hole_min(11.2, 12.1), hole_max = hole_min + Eigen::Vector2d::Constant(hole_side);
  roofAndClearedGroundBut(s, hole_min, hole_max);
  s.sampler.horizontal(s.target, hole_min, hole_max, 0.0, false);
  return s.measure();
}
}  // namespace

TEST(VolumeFromFootprintHoles, ARemovedBlockSeenWithAHoleInItsRoofCountsWhole) {
  const auto v = aBlockWithAHoleInItsOldRoof(kSpacing, 2.0);
  EXPECT_NEAR(v.removed_m3, 480.0, 0.01 * 480.0);
  EXPECT_LT(v.added_m3, 0.01 * 480.0);
}

// A 3 x 3 m hole surveyed at half the spacing: the cells are smaller (four times the points), the hole is
// not. Rings counted in cells would reach about half as far and leave the hole unmeasured.
TEST(VolumeFromFootprintHoles, TheHoleIsFilledWhateverTheDensity) {
  const auto v = aBlockWithAHoleInItsOldRoof(kSpacing / 2, 3.0);
  EXPECT_LT(v.grid_size, 0.75 * aBlockWithAHoleInItsOldRoof(kSpacing, 3.0).grid_size)
      << "the denser survey should have smaller cells";
  EXPECT_NEAR(v.removed_m3, 480.0, 0.01 * 480.0);
  EXPECT_LT(v.added_m3, 0.01 * 480.0);
}

// A 2 x 2 m pillar inside the block stands on both dates: its top is unchanged (a hole in the footprint,
// enclosed), its walls are new in the target. Measured like any cell, it adds nothing: 480 - 24 m3.
TEST(VolumeFromFootprintHoles, AnUnchangedPillarInsideTheClearedBlockIsNotRemoved) {
  Site s;
  groundAndWalls(s);
  const Eigen::Vector2d pillar_min(11.2, 12.1), pillar_max(13.2, 14.1);
  roofAndClearedGroundBut(s, pillar_min, pillar_max);
  s.sampler.horizontal(s.reference, pillar_min, pillar_max, kHeight, false);
  s.sampler.horizontal(s.target, pillar_min, pillar_max, kHeight, false);
  const Eigen::Vector2d corners[4] = {pillar_min, {pillar_max.x(), pillar_min.y()}, pillar_max, {pillar_min.x(), pillar_max.y()}};
  for (int i = 0; i < 4; ++i) s.sampler.wall(s.target, corners[i], corners[(i + 1) % 4], 0.0, kHeight, true);
  const auto v = s.measure();
  EXPECT_NEAR(v.removed_m3, 456.0, 0.01 * 456.0);
  EXPECT_LT(v.added_m3, 0.01 * 456.0);
}

}  // namespace volchange
