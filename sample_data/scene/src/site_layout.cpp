#include "site_layout.h"

#include "plane_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace volchange::scene::detail {

double Heap::volume() const {
  return M_PI * height / 3.0 * (base_radius * base_radius + base_radius * top_radius + top_radius * top_radius);
}

double Heap::heightAt(double rho) const {
  if (rho > base_radius) return -std::numeric_limits<double>::infinity();
  if (rho <= top_radius) return height;
  return height * (base_radius - rho) / (base_radius - top_radius);
}

double Heap::distanceToSolid(double rho, double z) const {
  if (z >= 0.0 && z <= height && rho <= base_radius - z * (base_radius - top_radius) / height) return 0.0;
  const Eigen::Vector2d p(rho, z);
  return std::min({distanceToSegment(p, {0.0, 0.0}, {base_radius, 0.0}),
                   distanceToSegment(p, {base_radius, 0.0}, {top_radius, height}),
                   distanceToSegment(p, {top_radius, height}, {0.0, height})});
}

double Heap::distanceToSurfaceFromInside(double rho, double z) const {
  const Eigen::Vector2d p(rho, z);
  return std::min(distanceToSegment(p, {base_radius, 0.0}, {top_radius, height}),
                  distanceToSegment(p, {top_radius, height}, {0.0, height}));
}

double Pit::volume() const { return M_PI * depth * radius * radius / 3.0; }

double Pit::maxSlope() const { return 8.0 / (3.0 * std::sqrt(3.0)) * depth / radius; }

double Terrain::maxSlope() const {
  double slope = 0.35;
  for (const Pit& p : pits) slope += p.maxSlope();
  return slope;
}

double Terrain::height(double x, double y) const { return height(x, y, nullptr); }

namespace {
/// The pits' (negative) contribution to the height at (x, y), its gradient added to \p gradient.
double pitsHeight(const std::vector<Pit>& pits, double x, double y, Eigen::Vector2d* gradient) {
  double h = 0.0;
  for (const Pit& p : pits) {
    const double ex = x - p.centre.x(), ey = y - p.centre.y();
    const double r2 = ex * ex + ey * ey, R2 = p.radius * p.radius;
    if (r2 >= R2) continue;
    const double v = 1.0 - r2 / R2;
    h -= p.depth * v * v;
    // d/dx of -depth v^2 = -2 depth v dv/dx, dv/dx = -2 ex / R^2.
    if (gradient) *gradient += 4.0 * p.depth * v / R2 * Eigen::Vector2d(ex, ey);
  }
  return h;
}
}  // namespace

double Terrain::height(double x, double y, Eigen::Vector2d* gradient) const {
  if (gradient) gradient->setZero();
  // Distance outside the pad and its direction: the blend weight w rises from 0 to 1 over `blend`.
  const double dx = x < pad_min.x() ? x - pad_min.x() : (x > pad_max.x() ? x - pad_max.x() : 0.0);
  const double dy = y < pad_min.y() ? y - pad_min.y() : (y > pad_max.y() ? y - pad_max.y() : 0.0);
  const double d = std::sqrt(dx * dx + dy * dy);
  const double pit = pits.empty() ? 0.0 : pitsHeight(pits, x, y, gradient);
  if (d <= 0.0) return pit;
  const double t = std::min(1.0, d / blend);
  const double w = t * t * (3.0 - 2.0 * t);
  const double s = scale;
  const double ka = 2.0 * M_PI / (41.0 * s), kb = 2.0 * M_PI / (33.0 * s), kc = 2.0 * M_PI / (57.0 * s);
  double sa, ca, sb, cb, sc, cc;
  sincos(ka * x + 0.5, &sa, &ca);
  sincos(kb * y - 0.8, &sb, &cb);
  sincos(kc * (x - 0.6 * y) + 1.3, &sc, &cc);
  const double u = s * (0.7 * sa * cb + 0.35 * sc);
  if (gradient) {
    const Eigen::Vector2d du(s * (0.7 * ka * ca * cb + 0.35 * kc * cc), s * (-0.7 * kb * sa * sb - 0.21 * kc * cc));
    const double dw = t < 1.0 ? 6.0 * t * (1.0 - t) / blend : 0.0;  // dw/dd
    *gradient += w * du + u * dw * Eigen::Vector2d(dx / d, dy / d);
  }
  return w * u + pit;
}

Eigen::Vector2d Terrain::gradient(double x, double y) const {
  Eigen::Vector2d g;
  height(x, y, &g);
  return g;
}

bool Tree::shadesXY(double x, double y) const {
  const double ex = (x - crown_centre.x()) / crown_radii.x();
  const double ey = (y - crown_centre.y()) / crown_radii.y();
  return ex * ex + ey * ey < 1.0;
}

SiteState SiteLayout::stateAt(int date) const {
  SiteState s;
  for (const Box& b : boxes)
    if (b.first_date <= date && date < b.gone_date) s.boxes.push_back(b);
  for (const Heap& h : heaps)
    if (h.first_date <= date && date < h.gone_date) s.heaps.push_back(h);
  return s;
}

namespace {

// The building: wing A split into A1 (west) and A2 (east), wing B north of A1 (an L), on a 0.3 m slab,
// five storeys of 3 m. Dates of the schedule (0-based): a block with gone_date g is removed in interval
// g - 1 -> g.
constexpr double kSlab = 0.3;
constexpr double kStorey = 3.0;
constexpr int kStoreys = 5;

struct Footprint {
  double x0, y0, x1, y1;
};

}  // namespace

SiteLayout makeSiteLayout(double s) {
  SiteLayout layout;
  layout.extent_min = Eigen::Vector2d(-40.0, -35.0) * s;
  layout.extent_max = Eigen::Vector2d(40.0, 35.0) * s;
  layout.radius = 0.5 * (layout.extent_max - layout.extent_min).norm();
  layout.terrain.pad_min = Eigen::Vector2d(-25.0, -20.0) * s;
  layout.terrain.pad_max = Eigen::Vector2d(21.0, 20.0) * s;
  layout.terrain.blend = 8.0 * s;
  layout.terrain.scale = s;

  int next_id = 0;
  auto box = [&](double x0, double y0, double z0, double x1, double y1, double z1, PointClass kind, int first,
                 int gone) {
    Box b;
    b.min = Eigen::Vector3d(x0, y0, z0) * s;
    b.max = Eigen::Vector3d(x1, y1, z1) * s;
    b.kind = kind;
    b.id = next_id++;
    b.first_date = first;
    b.gone_date = gone;
    layout.boxes.push_back(b);
  };

  const Footprint a1{-15.0, -6.0, -3.0, 6.0}, a2{-3.0, -6.0, 9.0, 6.0}, b{-15.0, 6.0, -5.0, 16.0};
  // gone_date per storey (index 0 = ground storey); kMaxDates = never removed within the schedule.
  const int a1_gone[kStoreys] = {4, 3, 3, 3, 3};
  const int a2_gone[kStoreys] = {3, 3, 2, 2, 1};
  const int b_gone[kStoreys] = {2, 2, 2, 2, 2};
  for (const Footprint& f : {a1, a2, b}) box(f.x0, f.y0, 0.0, f.x1, f.y1, kSlab, PointClass::Building, 0, kMaxDates);
  for (int k = 0; k < kStoreys; ++k) {
    const double z0 = kSlab + k * kStorey, z1 = z0 + kStorey;
    box(a1.x0, a1.y0, z0, a1.x1, a1.y1, z1, PointClass::Building, 0, a1_gone[k]);
    box(a2.x0, a2.y0, z0, a2.x1, a2.y1, z1, PointClass::Building, 0, a2_gone[k]);
    box(b.x0, b.y0, z0, b.x1, b.y1, z1, PointClass::Building, 0, b_gone[k]);
  }
  const double roof = kSlab + kStoreys * kStorey;
  // A2's parapet (1 m high, 0.25 m thick, along its outer edges) goes with A2's top storey.
  box(-3.0, -6.0, roof, 9.0, -5.75, roof + 1.0, PointClass::Building, 0, a2_gone[kStoreys - 1]);
  box(-3.0, 5.75, roof, 9.0, 6.0, roof + 1.0, PointClass::Building, 0, a2_gone[kStoreys - 1]);
  box(8.75, -5.75, roof, 9.0, 5.75, roof + 1.0, PointClass::Building, 0, a2_gone[kStoreys - 1]);
  // A1's stair housing goes with A1's top storey.
  box(-12.0, -2.0, roof, -9.0, 1.0, roof + 2.5, PointClass::Building, 0, a1_gone[kStoreys - 1]);

  // Unchanging surroundings: the neighbour stands on the undulating ground (its base below it).
  box(24.0, -26.0, -3.0, 34.0, -14.0, 7.5, PointClass::NeighbourBuilding, 0, kMaxDates);
  box(-23.5, -5.0, 0.0, -19.0, -3.2, 0.9, PointClass::Vehicle, 0, kMaxDates);
  box(-22.4, -4.95, 0.9, -20.2, -3.25, 1.45, PointClass::Vehicle, 0, kMaxDates);
  // A site container arrives in interval 1 and leaves in interval 5.
  box(-1.0, 10.0, 0.0, 5.0, 12.44, 2.59, PointClass::Container, 1, 5);

  auto heap = [&](double cx, double cy, double base_r, double top_r, double h, int pile, int first, int gone) {
    Heap p;
    p.centre = Eigen::Vector2d(cx, cy) * s;
    p.base_radius = base_r * s;
    p.top_radius = top_r * s;
    p.height = h * s;
    p.id = static_cast<int>(layout.heaps.size());
    p.pile = pile;
    p.first_date = first;
    p.gone_date = gone;
    layout.heaps.push_back(p);
  };
  // Pile 0 appears in interval 2, is cut down to a lower heap of the same slope (0.75) in interval 3 and
  // taken away in interval 5; pile 1 appears in interval 4.
  heap(14.0, 12.0, 5.0, 1.0, 3.0, 0, 2, 3);
  heap(14.0, 12.0, 3.5, 3.5 - 1.8 / 0.75, 1.8, 0, 3, 5);
  heap(-3.0, -12.5, 4.0, 0.6, 2.4, 1, 4, kMaxDates);

  auto tree = [&](double x, double y, double trunk_r, double crown_z, double rx, double rz) {
    Tree t;
    t.base = Eigen::Vector3d(x * s, y * s, 0.0);
    t.base.z() = layout.terrain.height(t.base.x(), t.base.y());
    t.trunk_radius = trunk_r * s;
    t.crown_centre = t.base + Eigen::Vector3d(0.0, 0.0, crown_z * s);
    t.crown_radii = Eigen::Vector3d(rx, rx, rz) * s;
    layout.trees.push_back(t);
  };
  tree(-19.5, 1.0, 0.2, 5.5, 2.3, 2.8);  // beside A1's west facade: it hides the facade's foot
  tree(-31.0, 17.0, 0.25, 6.0, 3.0, 3.2);
  tree(28.0, 21.0, 0.2, 5.0, 2.5, 2.6);
  tree(-33.0, -24.0, 0.3, 6.5, 3.2, 3.5);
  tree(10.0, -28.0, 0.2, 5.2, 2.6, 2.9);
  return layout;
}

int intervalDays(int interval) {
  static const int kDays[kMaxDates - 1] = {14, 9, 23, 17, 28};
  return kDays[interval];
}

IntervalVolumes analyticVolumes(const SiteLayout& layout, int from, int to) {
  IntervalVolumes v;
  auto present = [](int first, int gone, int date) { return first <= date && date < gone; };
  for (const Box& b : layout.boxes) {
    const bool was = present(b.first_date, b.gone_date, from), is = present(b.first_date, b.gone_date, to);
    if (was && !is) v.removed_m3 += b.volume();
    if (is && !was) v.added_m3 += b.volume();
  }
  std::map<int, std::pair<double, double>> piles;  // pile -> (volume at from, volume at to)
  for (const Heap& h : layout.heaps) {
    auto& p = piles[h.pile];
    if (present(h.first_date, h.gone_date, from)) p.first += h.volume();
    if (present(h.first_date, h.gone_date, to)) p.second += h.volume();
  }
  for (const auto& [pile, vol] : piles) {
    (void)pile;
    if (vol.second > vol.first) v.added_m3 += vol.second - vol.first;
    else v.removed_m3 += vol.first - vol.second;
  }
  return v;
}

}  // namespace volchange::scene::detail
