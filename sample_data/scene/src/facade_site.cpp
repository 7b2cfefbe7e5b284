// The facade family: a close-range survey (0.03-0.05 m spacing, millimetre noise) of a 12 m wide,
// three-storey facade with a 4 x 3 grid of window openings (0.3 m deep reveals). Between the dates:
// one to three openings bricked up flush, one or two balconies added, a storey added on top.
//
// The site's solids must form a height field (site_layout.h), which a facade with openings and
// balconies is not when standing. So it is built lying on its back, the facade facing up (+z), and
// stood up by FamilySite::orientation: layout (x, y, z) -> site (x, -z, y), the facade facing -y,
// the layout's y becoming the height. The layout's ground (z = 0) becomes a plane 3.3 m behind the
// facade, seen around it; the body's top face in the layout is the facade, its +y side the roof.

#include "family_site.h"

#include <algorithm>
#include <vector>

namespace volchange::scene::detail {

namespace {
constexpr double kWidth = 12.0, kHeight = 9.0;      // facade, m
constexpr double kBody = 3.0, kReveal = 0.3;        // depth behind the front layer, depth of an opening
constexpr double kWindowWidth = 1.2, kWindowHeight = 1.5;
const double kColumns[4] = {1.5, 4.5, 7.5, 10.5};   // window centres across
const double kSills[3] = {0.9, 3.9, 6.9};           // window bottoms up the facade
}  // namespace

FamilySite makeFacadeSite(RandomStream& rng) {
  FamilySite site = sensor(rng, 0.03, 0.05, 0.003, 0.008, 0.5, 0.1);  // reveals, roof and sides seen obliquely
  site.orientation << 1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0;
  SiteLayout& layout = site.layout;
  setGround(layout, {-3.0, -0.5}, {13.0, 13.0}, {-4.0, -1.5}, {14.0, 14.0}, 1.0, 0.3);

  addBox(layout, {0.0, 0.0, 0.0}, {kWidth, kHeight, kBody}, PointClass::Building, 0, kMaxDates);
  // The front layer: full bands between the window rows, piers between the windows in each row.
  const double front0 = kBody, front1 = kBody + kReveal;
  double y = 0.0;
  for (const double sill : kSills) {
    addBox(layout, {0.0, y, front0}, {kWidth, sill, front1}, PointClass::Building, 0, kMaxDates);
    double x = 0.0;
    for (const double c : kColumns) {
      addBox(layout, {x, sill, front0}, {c - 0.5 * kWindowWidth, sill + kWindowHeight, front1}, PointClass::Building, 0,
             kMaxDates);
      x = c + 0.5 * kWindowWidth;
    }
    addBox(layout, {x, sill, front0}, {kWidth, sill + kWindowHeight, front1}, PointClass::Building, 0, kMaxDates);
    y = sill + kWindowHeight;
  }
  addBox(layout, {0.0, y, front0}, {kWidth, kHeight, front1}, PointClass::Building, 0, kMaxDates);

  // Openings bricked up flush with the facade.
  std::vector<int> windows(12);
  for (int k = 0; k < 12; ++k) windows[static_cast<std::size_t>(k)] = k;
  const int bricked = 1 + static_cast<int>(rng.uniform() * 3.0);
  for (int k = 0; k < bricked; ++k) {
    const auto pick = k + static_cast<int>(rng.uniform() * (12 - k));
    std::swap(windows[static_cast<std::size_t>(k)], windows[static_cast<std::size_t>(pick)]);
    const int w = windows[static_cast<std::size_t>(k)];
    const double c = kColumns[w % 4], sill = kSills[w / 4];
    addBox(layout, {c - 0.5 * kWindowWidth, sill, front0}, {c + 0.5 * kWindowWidth, sill + kWindowHeight, front1},
           PointClass::Building, 1, kMaxDates);
  }
  // Balconies (floor and solid balustrade, 1.1 m high, 1.2 m deep) on the full bands above the
  // ground-floor and first-floor windows, where nothing is open behind them.
  const int balconies = 1 + static_cast<int>(rng.uniform() * 2.0);
  for (int k = 0; k < balconies; ++k) {
    const double band = kSills[k] + kWindowHeight;  // the band from here to the next sill is 1.5 m tall
    const double x0 = rng.uniform(0.3, kWidth - 3.3);
    addBox(layout, {x0, band + 0.2, front1}, {x0 + 3.0, band + 1.3, front1 + 1.2}, PointClass::Building, 1, kMaxDates);
  }
  // A storey added on top, its facade flush with the front layer.
  addBox(layout, {0.0, kHeight, 0.0}, {kWidth, kHeight + 3.0, front1}, PointClass::Building, 1, kMaxDates);
  // A shrub beside the facade.
  addTree(layout, -1.8, 3.0, 0.08, 2.2, 1.0, 1.2);
  site.after_terrain = layout.terrain;
  return site;
}

}  // namespace volchange::scene::detail
