// The yard family: a flat car park and storage yard (60 x 50 m) with rows of bays for cars, a row for
// shipping containers and a row for pallet stacks. On the first date most bays are taken; by the
// second, a third of the objects have moved to other free bays of their row, some have left, some
// have arrived. Objects never overlap (each bay holds one), so the analytic volumes are the volumes
// of the boxes that went and came.

#include "family_site.h"

#include <algorithm>
#include <vector>

namespace volchange::scene::detail {

namespace {

enum class Item { Car, Container, Pallets };

struct Bay {
  Eigen::Vector2d centre;
  Item item;
};

/// The object of \p item at \p bay, present on [first, gone): a car is a body and a cabin on it.
void addItem(SiteLayout& layout, const Bay& bay, RandomStream& rng, int first, int gone) {
  const Eigen::Vector2d c = bay.centre;
  switch (bay.item) {
    case Item::Car: {
      const double length = rng.uniform(4.0, 5.0), width = rng.uniform(1.7, 1.9), body = rng.uniform(0.8, 1.0);
      const Eigen::Vector3d lo(c.x() - 0.5 * width, c.y() - 0.5 * length, 0.0);
      const Eigen::Vector3d hi(c.x() + 0.5 * width, c.y() + 0.5 * length, body);
      addBox(layout, lo, hi, PointClass::Vehicle, first, gone);
      const double cabin = rng.uniform(0.5, 0.7), cabin_length = 0.55 * length;
      addBox(layout, Eigen::Vector3d(lo.x() + 0.05, c.y() - 0.4 * cabin_length, body),
             Eigen::Vector3d(hi.x() - 0.05, c.y() + 0.6 * cabin_length, body + cabin), PointClass::Vehicle, first, gone);
      break;
    }
    case Item::Container: {
      const double length = rng.uniform() < 0.5 ? 6.06 : 3.0;  // a 20 ft or a 10 ft box
      addBox(layout, Eigen::Vector3d(c.x() - 0.5 * length, c.y() - 1.22, 0.0),
             Eigen::Vector3d(c.x() + 0.5 * length, c.y() + 1.22, 2.59), PointClass::Container, first, gone);
      break;
    }
    case Item::Pallets: {
      const double height = rng.uniform(0.9, 1.8);
      addBox(layout, Eigen::Vector3d(c.x() - 0.6, c.y() - 0.5, 0.0), Eigen::Vector3d(c.x() + 0.6, c.y() + 0.5, height),
             PointClass::Container, first, gone);
      break;
    }
  }
}

}  // namespace

FamilySite makeYardSite(RandomStream& rng) {
  FamilySite site = sensor(rng, 0.15, 0.25, 0.015, 0.03, 0.7, 0.15);
  SiteLayout& layout = site.layout;
  setGround(layout, {-30.0, -25.0}, {30.0, 25.0}, {-27.0, -22.0}, {27.0, 22.0}, 6.0, 1.0);

  std::vector<Bay> bays;
  for (const double y : {-15.0, -8.5, -2.0, 4.5})  // car rows: 2.6 m bays
    for (double x = -24.0; x <= 24.0; x += 2.6) bays.push_back({{x, y}, Item::Car});
  for (double x = -21.0; x <= 21.0; x += 7.0) bays.push_back({{x, 12.0}, Item::Container});
  for (double x = -24.0; x <= 24.0; x += 2.0) bays.push_back({{x, 18.5}, Item::Pallets});

  // Date 0: 70% of the bays taken. Then each object stays (55%), moves to a free bay of its row's
  // kind (30%) or leaves (15%); a few new ones arrive in bays still free.
  std::vector<int> state(bays.size(), 0);  // 0 free, 1 taken on both dates, 2 taken on date 0 only, 3 on date 1 only
  for (int& s : state) s = rng.uniform() < 0.7 ? 1 : 0;
  for (std::size_t i = 0; i < bays.size(); ++i) {
    if (state[i] != 1) continue;
    const double u = rng.uniform();
    if (u < 0.55) continue;
    state[i] = 2;
    if (u >= 0.85) continue;  // left the yard
    std::vector<std::size_t> free;
    for (std::size_t j = 0; j < bays.size(); ++j)
      if (state[j] == 0 && bays[j].item == bays[i].item) free.push_back(j);
    if (free.empty()) continue;
    state[free[std::min(free.size() - 1, static_cast<std::size_t>(rng.uniform() * free.size()))]] = 3;
  }
  for (std::size_t i = 0; i < bays.size(); ++i)
    if (state[i] == 0 && rng.uniform() < 0.15) state[i] = 3;
  for (std::size_t i = 0; i < bays.size(); ++i) {
    if (state[i] == 0) continue;
    const int first = state[i] == 3 ? 1 : 0, gone = state[i] == 2 ? 1 : kMaxDates;
    addItem(layout, bays[i], rng, first, gone);
  }
  // Trees along the north and south edges.
  for (const Eigen::Vector2d& t : {Eigen::Vector2d(-27.5, 23.5), Eigen::Vector2d(-10.0, 23.5), Eigen::Vector2d(8.0, 23.5),
                                   Eigen::Vector2d(27.0, -22.0), Eigen::Vector2d(-27.0, -21.5)})
    addTree(layout, t.x(), t.y(), 0.2, rng.uniform(4.5, 6.0), rng.uniform(1.8, 2.6), rng.uniform(2.0, 2.8));
  site.after_terrain = layout.terrain;
  return site;
}

}  // namespace volchange::scene::detail
