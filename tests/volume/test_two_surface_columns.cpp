// A canopy column: one date holds two surfaces over the same place (a roof slab over ground it also saw),
// the other only the ground. The top surface sets the height whatever the points' or the dates' order,
// a warning names the columns, and the 95% interval reaches from the slab alone (the air under it is
// not solid) to the full column (what a surface model counts).

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace volchange {
namespace {

using Volume = VolumeFromChangedVoxels;
constexpr double kSpacing = 0.15, kNoise = 0.02, kLeaf = 0.1;
const Eigen::Vector2d kRoofMin(10.13, 10.37), kRoofMax(14.13, 14.37);  // 4 x 4 m, off the lattice
constexpr double kRoofHeight = 3.0;
constexpr double kColumn = 4.0 * 4.0 * kRoofHeight;  // 48 m3 under the roof's top

/// Ground over the whole site in both dates; the reference also the roof slab (changed). The target's
/// ground under the roof is labelled changed too, as a detector does where it saw the reference's roof
/// over it: the change extent then reaches the ground, and the reference's column holds both surfaces.
/// \p order_seed shuffles both clouds' points (with their labels).
test::SitePair canopyPair(std::uint32_t order_seed) {
  test::SitePair p;
  test::SiteSampler s(kSpacing, kNoise, 7);
  const auto under = [](double x, double y) {
    return x >= kRoofMin.x() && x <= kRoofMax.x() && y >= kRoofMin.y() && y <= kRoofMax.y();
  };
  const auto outside = [&](double x, double y) { return !under(x, y); };
  s.horizontal(p.reference, {0, 0}, {25, 25}, 0.0, false);
  s.horizontal(p.reference, kRoofMin, kRoofMax, kRoofHeight, true);
  s.horizontal(p.target, {0, 0}, {25, 25}, 0.0, false, outside);
  s.horizontal(p.target, {0, 0}, {25, 25}, 0.0, true, under);
  std::vector<std::uint8_t> labels[2] = {s.changedOf(p.reference), s.changedOf(p.target)};
  PointCloud* clouds[2] = {&p.reference, &p.target};
  std::mt19937 rng(order_seed);
  for (int d = 0; d < 2 && order_seed != 0; ++d) {
    std::vector<std::size_t> order(clouds[d]->size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    PointCloud shuffled = *clouds[d];
    std::vector<std::uint8_t> moved(order.size());
    for (std::size_t i = 0; i < order.size(); ++i)
      shuffled.points[i] = clouds[d]->points[order[i]], moved[i] = labels[d][order[i]];
    *clouds[d] = shuffled;
    labels[d] = moved;
  }
  p.voxels = voxelsOfChangedPoints(p.reference, labels[0], p.target, labels[1], kLeaf);
  return p;
}

Volume::Summary measure(const PointCloud& reference, const PointCloud& target, const ChangedVoxels& voxels) {
  Volume volume;
  volume.setReferenceCloud(reference);
  volume.setTargetCloud(target);
  volume.setChangedVoxels(voxels);
  return volume.compute();
}

TEST(TwoSurfaceColumns, ACanopyColumnIsMeasuredFromItsTopWhateverTheOrder) {
  double first = -1.0;
  for (const std::uint32_t order : {0u, 1u, 2u}) {
    const test::SitePair p = canopyPair(order);
    const Volume::Summary forward = measure(p.reference, p.target, p.voxels);
    const Volume::Summary backward = measure(p.target, p.reference, p.voxels);
    std::cout << "point order " << order << ": " << forward.BriefReport() << "\n  swapped: " << backward.BriefReport()
              << "\n";
    // The top surface: the full column under the roof, removed one way, added the other.
    EXPECT_NEAR(forward.removed_m3, kColumn, 0.03 * kColumn) << order;
    EXPECT_NEAR(backward.added_m3, kColumn, 0.03 * kColumn) << order;
    if (first < 0.0) first = forward.removed_m3;
    EXPECT_NEAR(forward.removed_m3, first, 1e-6 * kColumn) << "the points' order changes nothing";
    EXPECT_LT(forward.added_m3, 0.01 * kColumn);
    EXPECT_LT(backward.removed_m3, 0.01 * kColumn);
    // Said, and the interval honest about it: from the slab alone (the space under it was seen empty)
    // to the column (the estimate is 2-3% short of it: some ground points under the roof's edge stay
    // uncovered and are the nearest to a few samples; the edge cells' error holds that).
    for (const Volume::Summary* v : {&forward, &backward}) {
      EXPECT_GT(v->cells_two_surface, 0);
      EXPECT_FALSE(v->warnings.empty());
    }
    const VolumeInterval& removed = forward.removed_interval;
    const VolumeInterval& added = backward.added_interval;
    const double slab = 4.0 * 4.0 * (2.0 * kLeaf);  // the roof's own voxels
    EXPECT_LT(removed.lo95(), slab);
    EXPECT_LT(added.lo95(), slab);
    EXPECT_GT(removed.hi95(), kColumn);
    EXPECT_GT(added.hi95(), kColumn);
    EXPECT_EQ(forward.removed_m3, backward.added_m3) << "the same cells, the same heights";
  }
}

TEST(TwoSurfaceColumns, AFootprintEdgeIsNotTwoSurfaces) {
  // A roof with walls on seen ground, removed: ground beside the walls and the roof's edge meet in plane
  // at every footprint edge, and none of it is a canopy.
  test::SitePair p;
  test::SiteSampler s(kSpacing, kNoise, 9);
  const auto outside = [](double x, double y) {
    return !(x >= kRoofMin.x() && x <= kRoofMax.x() && y >= kRoofMin.y() && y <= kRoofMax.y());
  };
  s.horizontal(p.reference, {0, 0}, {25, 25}, 0.0, false, outside);
  s.box(p.reference, kRoofMin, kRoofMax, 0.0, kRoofHeight, true);
  s.horizontal(p.target, {0, 0}, {25, 25}, 0.0, false, outside);
  s.horizontal(p.target, kRoofMin, kRoofMax, 0.0, true);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  const Volume::Summary v = measure(p.reference, p.target, p.voxels);
  std::cout << v.BriefReport() << "\n";
  EXPECT_EQ(v.cells_two_surface, 0);
  EXPECT_TRUE(v.warnings.empty());
  EXPECT_NEAR(v.removed_m3, kColumn, 0.02 * kColumn);
}

}  // namespace
}  // namespace volchange
