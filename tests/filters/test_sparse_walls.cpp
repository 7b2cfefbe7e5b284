// Sparse nadir airborne LiDAR: a wall is seen by a few points, a sixteenth as dense as the roofs and the
// ground, each as alone in its neighbourhood as an outlier floating in free space. The walls of a
// building razed between the dates are change; the walls of one that stands, and the outliers in the
// air, are not.

#include "synthetic_site.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace volchange {
namespace {

enum Label : std::uint8_t { kStable = 0, kRazedRoof = 1, kRazedWall = 2, kStandingWall = 3, kOutlier = 4, kFoot = 5, kBared = 6, kRim = 7 };

struct Pair {
  test::LabelledCloud reference, target;
};

/// An 80 x 80 m block on flat ground: a 14 x 14 x 9 m building that stands, and a 16 x 12 x 8 m one razed
/// between the dates. Roofs and ground every 0.8 m (the first date; 1.0 m on the second: 1.6 and 1.0
/// points/m^2), walls every 3.2 m (a sixteenth of that density), 4 cm noise. Free outliers in the air,
/// 0.3% of each date's points, 2-25 m up, away from the buildings. A wall's lowest 0.5 m is its foot: within
/// a few noises of the ground the other date still holds, in neither count.
Pair site() {
  Pair y;
  const double noise = 0.04;
  const Eigen::Vector3d standing_lo(50.0, 50.0, 0.0), standing_hi(64.0, 64.0, 9.0);
  const Eigen::Vector3d razed_lo(15.0, 20.0, 0.0), razed_hi(31.0, 32.0, 8.0);
  const auto inFootprint = [](const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return test::overFootprint(p, lo, hi);
  };
  for (int d = 0; d < 2; ++d) {
    test::LabelledCloud& out = d == 0 ? y.reference : y.target;
    const double spacing = d == 0 ? 0.8 : 1.0;
    test::SurfaceSampler surfaces(d == 0 ? 31u : 32u, spacing, noise), walls(d == 0 ? 33u : 34u, 4.0 * spacing, noise);
    const bool razed_there = d == 0;
    // The ground the razed building stood on, bared on the second date (within 0.2 m of its walls, a few
    // noises, the rim: in neither count).
    const Eigen::Vector3d rim(0.2, 0.2, 0.0);
    for (const Label l : {kStable, kBared, kRim})
      surfaces.rectangle(out, {0, 0, 0}, {80, 0, 0}, {0, 80, 0}, l, [&](const Eigen::Vector3d& p) {
        if (inFootprint(p, standing_lo, standing_hi) || (razed_there && inFootprint(p, razed_lo, razed_hi))) return true;
        const Label is = inFootprint(p, razed_lo + rim, razed_hi - rim) ? kBared
                         : inFootprint(p, razed_lo - rim, razed_hi + rim) ? kRim
                                                                           : kStable;
        return is != l;
      });
    const auto addBuilding = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Label roof, Label wall) {
      surfaces.rectangle(out, {lo.x(), lo.y(), hi.z()}, {hi.x() - lo.x(), 0, 0}, {0, hi.y() - lo.y(), 0}, roof);
      const std::size_t first = out.label.size();
      walls.sides(out, lo, hi, wall);
      for (std::size_t i = first; i < out.label.size(); ++i)
        if (out.cloud.points[i].z() < 0.5f) out.label[i] = kFoot;
    };
    addBuilding(standing_lo, standing_hi, kStable, kStandingWall);
    if (razed_there) addBuilding(razed_lo, razed_hi, kRazedRoof, kRazedWall);
    std::mt19937 rng(d == 0 ? 35u : 36u);
    std::uniform_real_distribution<double> across(0.0, 80.0), up(2.0, 25.0);
    const std::size_t outliers = out.label.size() * 3 / 1000;
    for (std::size_t i = 0; i < outliers;) {
      const Eigen::Vector3d p(across(rng), across(rng), up(rng));
      const Eigen::Vector3d margin(3.0, 3.0, 0.0);
      if (inFootprint(p, standing_lo - margin, standing_hi + margin) || inFootprint(p, razed_lo - margin, razed_hi + margin))
        continue;
      out.append(p, kOutlier), ++i;
    }
  }
  return y;
}

// Measured: before the points on a sparse wall under a roof that the other date lacks were told from
// outliers (PointVerdict::onSparseWall), 0.125 of the razed building's walls were flagged: the outlier
// test took them for points alone in free space, the floating test (dropFloatingChanges: linked three
// spacings apart, they make no component) and the surface-patch test (unsupportedChanges: the roof's
// plane does not pass through them) for an outlier cluster's. With the outlier test only, 0.375; with all
// three, 0.950; 0.850 with the roof required higher than the cylinder's radius over the point (not the
// wall's top metre: a heap's flank climbs less). The roof 1.000, the bared ground 0.780, standing walls,
// outliers and stable ground 0 either way.
TEST(SparseWalls, ARazedBuildingsSparseWallsAreFoundAndStandingWallsAndOutliersAreNot) {
  const Pair y = site();
  HierarchicalOctreeComparator comparator;
  test::compare(comparator, y.reference.cloud, y.target.cloud);
  // The share of each class's points flagged, on both dates, and its bounds (the bared ground: shown).
  test::expectFlaggedShares(comparator, y.reference, y.target,
                            {{kRazedRoof, "razed roof", 0.95, 1.0},
                             {kRazedWall, "razed walls", 0.8, 1.0},
                             {kBared, "bared ground", 0.0, 1.0},
                             {kStandingWall, "standing walls", 0.0, 0.02},
                             {kOutlier, "outliers", 0.0, 0.01},
                             {kStable, "stable ground", 0.0, 0.005}});
}

}  // namespace
}  // namespace volchange
