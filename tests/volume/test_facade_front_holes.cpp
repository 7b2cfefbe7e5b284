// A balcony added in front of a facade whose earlier survey saw nothing in front of it (a close-range
// survey of the facade alone: no ground before it, as on the facade family), and a storey on the roof,
// so that the change extent reaches the roof. The earlier date has a hole at the balcony; the ring of
// cells around it takes in the cells the facade's line crosses, whose seen surface is the old roof
// behind the facade. Filling the hole from them made the balcony's place a roof
// 9 m up in the earlier date and "removed" 5 m of it a cell (the facade family from its true changed
// space, seeds 2 and 3: 7.6 and 10.1 m3 removed where nothing was), and a cluster of outliers to one
// side of the hole did as much from the detector's changed space (seed 3: 12.4 m3).

#include "synthetic_site.h"

#include <volchange/filters/changed_point_voxels.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <gtest/gtest.h>

namespace volchange {
namespace {

using Volume = VolumeFromChangedVoxels;
constexpr double kSpacing = 0.05, kNoise = 0.005, kLeaf = 0.15;
const Eigen::Vector2d kLo(10.13, 10.37), kHi(22.13, 13.67);  // the building, 12 x 3.3 m, front face at kLo.y()
constexpr double kRoof = 9.0, kStorey = 3.0;
const Eigen::Vector2d kBalconyLo(14.0, kLo.y() - 1.0), kBalconyHi(17.0, kLo.y());
constexpr double kBalconyBottom = 2.6, kBalconyTop = 3.7;

/// The two dates; \p cluster_at: where the earlier date has a cluster of outliers in front of the facade.
test::SitePair facadePair(std::uint32_t seed, const Eigen::Vector3d* cluster_at) {
  test::SitePair p;
  test::SiteSampler s(kSpacing, kNoise, seed);
  // Both dates: the building's walls and the ground behind and beside it, none before it.
  const auto ground = [](double x, double y) { return !(x > kLo.x() && x < kHi.x() && y < kHi.y()); };
  for (PointCloud* date : {&p.reference, &p.target}) {
    s.wall(*date, kLo, {kHi.x(), kLo.y()}, 0.0, kRoof, false);
    s.wall(*date, {kLo.x(), kHi.y()}, kHi, 0.0, kRoof, false);
    s.wall(*date, kLo, {kLo.x(), kHi.y()}, 0.0, kRoof, false);
    s.wall(*date, {kHi.x(), kLo.y()}, kHi, 0.0, kRoof, false);
    s.horizontal(*date, {kLo.x() - 3.0, kLo.y()}, {kHi.x() + 3.0, kHi.y() + 3.0}, 0.0, false, ground);
  }
  s.horizontal(p.reference, kLo, kHi, kRoof, true);  // the old roof, under the target's new storey
  if (cluster_at)  // 0.3 m across: a clustered outlier, dense enough to pass as a surface
    s.horizontal(p.reference, cluster_at->head<2>(), cluster_at->head<2>() + Eigen::Vector2d(0.3, 0.3), cluster_at->z(),
                 false);
  s.box(p.target, kBalconyLo, kBalconyHi, kBalconyBottom, kBalconyTop, true);
  s.box(p.target, kLo, kHi, kRoof, kRoof + kStorey, true);
  p.voxels = voxelsOfChangedPoints(p.reference, s.changedOf(p.reference), p.target, s.changedOf(p.target), kLeaf);
  return p;
}

Volume::Summary measure(const test::SitePair& p) {
  Volume volume;
  volume.setReferenceCloud(p.reference);
  volume.setTargetCloud(p.target);
  volume.setChangedVoxels(p.voxels);
  const Volume::Summary v = volume.compute();
  std::cout << v.BriefReport() << "\n";
  return v;
}

const double kBalcony = (kBalconyHi - kBalconyLo).prod() * (kBalconyTop - kBalconyBottom);  // 3.3 m3

TEST(FacadeFrontHoles, ABalconyAddedBeforeAFacadeSeenAloneRemovesNothing) {
  const Volume::Summary v = measure(facadePair(31, nullptr));
  EXPECT_LT(v.removed_m3, 0.05 * kBalcony);  // measured 4.83 m3 (interval 4.62-5.14) before the fill looked at the ring cells' walls
  EXPECT_TRUE(v.removed_interval.contains(0.0));
}

TEST(FacadeFrontHoles, AClusterBesideTheBalconysPlaceIsNoRimOfItsHole) {
  // The earlier date's only surface in front of the facade: a cluster 1.2 m beside the balcony's place,
  // 7.9 m up. The balcony's hole has it on one side and nothing on the others.
  const Eigen::Vector3d cluster(kBalconyLo.x() - 1.5, kBalconyLo.y() + 0.3, 7.9);
  const Volume::Summary v = measure(facadePair(32, &cluster));
  EXPECT_LT(v.removed_m3, 0.05 * kBalcony);  // measured 4.10 m3 (interval 3.86-4.33) filled from one side
  EXPECT_TRUE(v.removed_interval.contains(0.0));
}

}  // namespace
}  // namespace volchange
