// The airborne LiDAR family: a 220 x 220 m block of a town seen from above at 0.7-2.5 points/m^2,
// walls barely sampled (a nadir sensor), undulating ground around a flat built-up pad. A 5 x 5 grid
// of 30 m lots: on the first date most lots hold a building (10-22 m footprints, 4-15 m high, some
// with a roof housing); by the second, a few are razed to the ground and a few new ones built on
// lots that were empty.

#include "family_site.h"

#include <cmath>

namespace volchange::scene::detail {

FamilySite makeAirborneSite(RandomStream& rng) {
  FamilySite site = sensor(rng, 0.7, 2.5, 0.03, 0.05, 0.06, 0.3);  // the first draw is a density, points/m^2
  site.spacing = 1.0 / std::sqrt(site.spacing);
  SiteLayout& layout = site.layout;
  setGround(layout, {-110.0, -110.0}, {110.0, 110.0}, {-80.0, -80.0}, {80.0, 80.0}, 15.0, 2.0);

  int razed = 0, built = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d lot(-60.0 + 30.0 * i, -60.0 + 30.0 * j);
      const double u = rng.uniform();
      int first = 0, gone = kMaxDates;
      if (u < 0.15) {  // empty on both dates: a tree or two
        addTree(layout, lot.x() + rng.uniform(-6.0, 6.0), lot.y() + rng.uniform(-6.0, 6.0), 0.3, rng.uniform(6.0, 9.0),
                rng.uniform(3.0, 5.0), rng.uniform(3.0, 4.0));
        continue;
      }
      if (u < 0.3) first = 1, ++built;
      else if (u < 0.5) gone = 1, ++razed;
      const double wx = rng.uniform(10.0, 22.0), wy = rng.uniform(10.0, 22.0), h = rng.uniform(4.0, 15.0);
      const Eigen::Vector3d lo(lot.x() - 0.5 * wx, lot.y() - 0.5 * wy, 0.0), hi(lot.x() + 0.5 * wx, lot.y() + 0.5 * wy, h);
      addBox(layout, lo, hi, PointClass::Building, first, gone);
      if (rng.uniform() < 0.4) {
        const Eigen::Vector3d c = 0.5 * (lo + hi);
        addBox(layout, Eigen::Vector3d(c.x() - 2.0, c.y() - 2.0, h), Eigen::Vector3d(c.x() + 2.0, c.y() + 2.0, h + 2.5),
               PointClass::Building, first, gone);
      }
    }
  }
  // Every seed has change: a lot razed and one built when the draws gave none.
  // (On the pad's margin, clear of every lot's footprint and of the street trees.)
  if (razed == 0) addBox(layout, {-79.5, -5.0, 0.0}, {-73.0, 5.0, 6.0}, PointClass::Building, 0, 1);
  if (built == 0) addBox(layout, {73.0, -5.0, 0.0}, {79.5, 5.0, 8.0}, PointClass::Building, 1, kMaxDates);
  // Street trees at a third of the crossings (5.6 m at least from any lot's footprint).
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      if (rng.uniform() < 0.33)
        addTree(layout, -75.0 + 30.0 * a, -75.0 + 30.0 * b, 0.3, rng.uniform(6.0, 9.0), rng.uniform(2.5, 4.5),
                rng.uniform(3.0, 4.0));
  site.after_terrain = layout.terrain;
  return site;
}

}  // namespace volchange::scene::detail
