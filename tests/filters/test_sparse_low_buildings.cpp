// The sparsest nadir airborne LiDAR (a point a metre or more apart): the automatic finest voxel is
// metres wide (7.5 m here), and a one-storey building razed or built between the dates is lower than
// the coarse node's sub-voxels. Its roof and the ground it stood on then fall in one sub-voxel, the
// coarse density vector barely changes, and without a finer look at the coarse node the finer depths
// under it are never examined: the whole building is lost before any point rule sees it.

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <utility>

namespace volchange {
namespace {

enum Label : std::uint8_t { kStable = 0, kRazedRoof = 1, kBuiltRoof = 2, kStandingRoof = 3, kWall = 4, kUnder = 5 };

/// A 120 x 120 m block on flat ground: a 16 x 16 x 10 m building that stands, a 24 x 20 x 4 m shed
/// razed between the dates, and a 22 x 22 x 3.5 m one built (wide enough to fill the smallest kept
/// component, 9 voxels, in one layer of 7.5 m voxels). Roofs and ground every 1.1 m on the first
/// date, 1.2 m on the second (0.83 and 0.69 points/m^2), walls every four spacings, 4 cm noise. The
/// ground under the razed and the built footprints, and every wall, are in neither count (kUnder,
/// kWall): this test is about the roofs, which nothing but the coarse stage can lose.
std::pair<test::LabelledCloud, test::LabelledCloud> site() {
  std::pair<test::LabelledCloud, test::LabelledCloud> y;
  const double noise = 0.04;
  const Eigen::Vector3d standing_lo(80.0, 80.0, 0.0), standing_hi(96.0, 96.0, 10.0);
  const Eigen::Vector3d razed_lo(15.0, 20.0, 0.0), razed_hi(39.0, 40.0, 4.0);
  const Eigen::Vector3d built_lo(25.0, 70.0, 0.0), built_hi(47.0, 92.0, 3.5);
  // The ground within 0.3 m of a wall (a few noises and the walls' sampling) counts with the footprint.
  const auto inFootprint = [](const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return test::overFootprint(p, lo, hi, 0.3);
  };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = d == 0 ? y.first : y.second;
    const double spacing = d == 0 ? 1.1 : 1.2;
    test::SurfaceSampler surfaces(d == 0 ? 41u : 42u, spacing, noise), walls(d == 0 ? 43u : 44u, 4.0 * spacing, noise);
    const bool razed_there = d == 0, built_there = d == 1;
    for (const Label l : {kStable, kUnder})
      surfaces.rectangle(out, {0, 0, 0}, {120, 0, 0}, {0, 120, 0}, l, [&](const Eigen::Vector3d& p) {
        if (inFootprint(p, standing_lo, standing_hi) || (razed_there && inFootprint(p, razed_lo, razed_hi)) ||
            (built_there && inFootprint(p, built_lo, built_hi)))
          return true;
        const Label is = inFootprint(p, razed_lo, razed_hi) || inFootprint(p, built_lo, built_hi) ? kUnder : kStable;
        return is != l;
      });
    const auto addBuilding = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Label roof) {
      surfaces.rectangle(out, {lo.x(), lo.y(), hi.z()}, {hi.x() - lo.x(), 0, 0}, {0, hi.y() - lo.y(), 0}, roof);
      walls.sides(out, lo, hi, kWall);
    };
    addBuilding(standing_lo, standing_hi, kStandingRoof);
    if (razed_there) addBuilding(razed_lo, razed_hi, kRazedRoof);
    if (built_there) addBuilding(built_lo, built_hi, kBuiltRoof);
  }
  return y;
}

// Measured: before the coarse node was also scored on its finest sub-voxels where its own are wider
// than HierarchicalOctreeComparator::kAutoCoarseSubvoxel, the razed roof was flagged on 0 of its points
// and the built one on 0 (leaf 7.5 m: both roofs and the ground under them in one 7.5 m sub-voxel);
// after, 0.998 and 1.000. The standing roof and the stable ground 0 either way.
TEST(SparseLowBuildings, AOneStoreyBuildingRazedOrBuiltIsFoundWhenTheLeafIsTallerThanIt) {
  const auto y = site();
  HierarchicalOctreeComparator comparator;
  const HierarchicalOctreeComparator::Summary summary = test::compare(comparator, y.first.cloud, y.second.cloud);
  std::printf("leaf %.2f m, depths %d..%d\n", summary.leaf_size, summary.coarse_depth, summary.depth);
  // The case this test is about: the finest voxel taller than both low roofs.
  ASSERT_GT(summary.leaf_size, 4.0);
  test::expectFlaggedShares(comparator, y.first, y.second,
                            {{kRazedRoof, "razed roof", 0.9, 1.0},
                             {kBuiltRoof, "built roof", 0.9, 1.0},
                             {kStandingRoof, "standing roof", 0.0, 0.01},
                             {kStable, "stable ground", 0.0, 0.005}});
}

}  // namespace
}  // namespace volchange
