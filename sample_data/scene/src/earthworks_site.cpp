// The earthworks family: 120 x 90 m of smooth undulating ground (1.5 m amplitude, no planes but a
// graded stockpile pad) surveyed by UAV photogrammetry. Five stockpiles on the pad: one grown, one
// shrunk (the phases of a pile share its centre and slope, so they nest and the volume change is the
// difference of two truncated cones), one new, one taken away and one left as it was; and an
// excavation dug into the undulating ground beside the pad (a smooth pit, volume pi depth r^2 / 3).

#include "family_site.h"

#include <cmath>

namespace volchange::scene::detail {

FamilySite makeEarthworksSite(RandomStream& rng) {
  FamilySite site = sensor(rng, 0.2, 0.35, 0.02, 0.035, 0.7, 0.15);
  SiteLayout& layout = site.layout;
  setGround(layout, {-60.0, -45.0}, {60.0, 45.0}, {-52.0, -37.0}, {2.0, 37.0}, 10.0, 1.5);

  // Piles at five well-separated spots of the pad (discs of 8.5 m at most, spots 23 m apart at least).
  const Eigen::Vector2d spots[5] = {{-38.0, -20.0}, {-38.0, 20.0}, {-14.0, -20.0}, {-14.0, 20.0}, {-26.0, 0.0}};
  // Role of each spot, rotated by the seed: 0 grown, 1 shrunk, 2 new, 3 taken away, 4 unchanged.
  const int turn = static_cast<int>(rng.uniform() * 5.0) % 5;
  for (int k = 0; k < 5; ++k) {
    const int role = (k + turn) % 5;
    const double slope = rng.uniform(0.6, 0.8);  // tan of the angle of repose, about 31-39 degrees
    const double h = rng.uniform(1.5, 3.0), top = rng.uniform(0.5, 1.5);
    const double base = top + h / slope;
    // The other phase: the same slope and centre, 0.5-1.2 m higher or lower.
    const double dh = rng.uniform(0.5, 1.2);
    const double h2 = role == 0 ? h + dh : h - std::min(dh, 0.6 * h);
    const double base2 = top + h2 / slope;
    switch (role) {
      case 0:
      case 1:
        addHeap(layout, spots[k], base, top, h, k, 0, 1);
        addHeap(layout, spots[k], base2, top, h2, k, 1, kMaxDates);
        break;
      case 2: addHeap(layout, spots[k], base, top, h, k, 1, kMaxDates); break;
      case 3: addHeap(layout, spots[k], base, top, h, k, 0, 1); break;
      default: addHeap(layout, spots[k], base, top, h, k, 0, kMaxDates); break;
    }
  }
  // A dump truck parked on the pad, and trees on the undulating ground.
  addBox(layout, {-5.0, -3.0, 0.0}, {-2.5, 4.5, 3.2}, PointClass::Vehicle, 0, kMaxDates);
  for (const Eigen::Vector2d& t : {Eigen::Vector2d(20.0, 35.0), Eigen::Vector2d(52.0, -36.0), Eigen::Vector2d(-55.0, 41.0),
                                   Eigen::Vector2d(14.0, -38.0)})
    addTree(layout, t.x(), t.y(), 0.25, rng.uniform(4.5, 6.5), rng.uniform(2.0, 3.2), rng.uniform(2.2, 3.0));
  // The excavation, dug between the dates into the undulating ground east of the pad.
  site.after_terrain = layout.terrain;
  Pit pit;
  pit.centre = Eigen::Vector2d(rng.uniform(34.0, 40.0), rng.uniform(-6.0, 6.0));
  pit.radius = rng.uniform(12.0, 16.0);
  pit.depth = rng.uniform(1.5, 3.0);
  site.after_terrain.pits.push_back(pit);
  return site;
}

}  // namespace volchange::scene::detail
