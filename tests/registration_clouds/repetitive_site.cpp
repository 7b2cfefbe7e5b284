#include "repetitive_site.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <sstream>

namespace volchange::test {

namespace {

constexpr double kHalfX = 45.0, kHalfY = 35.0;  // the site: 90 x 70 m
constexpr double kStorey = 3.2, kSlab = 0.3, kColumn = 0.6;
constexpr double kCarPitch = 6.0, kRowPitch = 5.0;

struct Rect {
  double x0, y0, x1, y1;
  bool contains(double x, double y, double margin = 0.0) const {
    return x > x0 - margin && x < x1 + margin && y > y0 - margin && y < y1 + margin;
  }
};

/// One site, both dates: what stands where, and what changed.
struct Layout {
  // What is sampled: ground over `site` (flat or gently undulating).
  Rect site{-kHalfX, -kHalfY, kHalfX, kHalfY};
  bool flat = false;
  // Garage: nx x ny bays of `bay` m from (gx, gy); bay strips [0, demolished_strips) along x are gone in date 2.
  double bay = 16.0, gx = 0, gy = 0;
  int nx = 3, ny = 2, storeys = 2, demolished_strips = 0;
  // A row of open bays instead of a deck on columns: a partition wall on every bay line and a back wall.
  bool walls = false;
  // Car rows: rows x stalls from (cx, cy); occupied[date][row * stalls + stall].
  double cx = 0, cy = 0;
  int rows = 3, stalls = 8;
  std::vector<std::uint8_t> occupied[2];
  // Facade block with windows every window_pitch m, two rows.
  Rect block{0, 0, 0, 0};
  double block_height = 10.0, window_pitch = 3.0;
  // Trees: (x, y, crown radius).
  std::vector<Eigen::Vector3d> trees;
  // A stockpile cone that appears in date 2 (radius 0: none).
  Eigen::Vector3d pile = Eigen::Vector3d::Zero();

  Rect garage() const { return {gx, gy, gx + nx * bay, gy + ny * bay}; }
  Rect demolished() const { return {gx, gy, gx + demolished_strips * bay, gy + ny * bay}; }
  Rect car(int row, int stall) const {
    const double x = cx + stall * kCarPitch, y = cy + row * kRowPitch;
    return {x, y, x + 4.5, y + 1.8};
  }
};

double undulating(double x, double y) { return 0.06 * std::sin(x / 23.0) * std::cos(y / 17.0) + 0.004 * x; }

double rubble(const Rect& r, double x, double y) {
  if (!r.contains(x, y)) return 0.0;
  const double u = (x - 0.5 * (r.x0 + r.x1)) / (0.5 * (r.x1 - r.x0)), v = (y - 0.5 * (r.y0 + r.y1)) / (0.5 * (r.y1 - r.y0));
  return std::max(0.0, 2.0 * (1.0 - u * u) * (1.0 - v * v));
}

double pileHeight(const Eigen::Vector3d& pile, double x, double y) {
  if (pile.z() <= 0.0) return 0.0;
  const double r = std::hypot(x - pile.x(), y - pile.y());
  return r < pile.z() ? 0.7 * (pile.z() - r) : 0.0;
}

/// The ambiguous site: the garage alone, every bay alike, on flat ground no larger than it.
Layout periodicLayout(const RepetitiveSiteOptions& o) {
  Layout l;
  l.bay = o.bay;
  l.nx = o.periodic_bays;
  l.ny = 2;
  l.storeys = 2;
  l.gx = -0.5 * l.nx * l.bay;
  l.gy = -0.5 * l.ny * l.bay;
  // Open ground a bay wide around it: the wide planes that check the scene's constraints need some.
  l.site = {l.gx - l.bay, l.gy - l.bay, -l.gx + l.bay, -l.gy + l.bay};
  l.flat = true;
  l.walls = true;
  l.rows = l.stalls = 0;
  return l;
}

Layout drawLayout(std::mt19937& rng, const RepetitiveSiteOptions& o) {
  const double bay = o.bay;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto between = [&](double a, double b) { return a + (b - a) * uni(rng); };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  Layout l;
  l.bay = bay;
  l.nx = integer(3, 4);
  l.ny = 2;
  l.storeys = integer(1, 3);
  l.gx = between(-kHalfX + 2.0, -kHalfX + 2.0 + (2 * kHalfX - 4.0 - l.nx * bay) * 0.5);
  l.gy = between(-kHalfY + 2.0, -kHalfY + 4.0);
  l.demolished_strips = integer(1, l.nx);
  // Cars north of the garage, the facade block east of the cars.
  l.rows = integer(2, 4);
  l.stalls = integer(5, 8);
  l.cx = between(-kHalfX + 3.0, -kHalfX + 8.0);
  l.cy = l.gy + l.ny * bay + between(3.0, 5.0);
  for (auto& date : l.occupied) {
    date.resize(std::size_t(l.rows * l.stalls));
    for (auto& o : date) o = uni(rng) < 0.75;
  }
  const double bx0 = std::max(l.garage().x1, l.cx + l.stalls * kCarPitch) + between(4.0, 7.0);
  const double length = std::min(kHalfX - 2.0 - bx0, between(18.0, 30.0));
  const double by0 = between(-10.0, 10.0);
  l.block = {bx0, by0, bx0 + std::max(8.0, length), by0 + between(10.0, 14.0)};
  l.block_height = between(8.0, 14.0);
  l.window_pitch = between(2.5, 3.5);
  const int trees = integer(3, 10);
  for (int attempt = 0; attempt < 200 && int(l.trees.size()) < trees; ++attempt) {
    const Eigen::Vector3d t(between(-kHalfX + 3, kHalfX - 3), between(-kHalfY + 3, kHalfY - 3), between(2.0, 3.2));
    const double m = t.z() + 1.0;
    bool free = !l.garage().contains(t.x(), t.y(), m) && !l.block.contains(t.x(), t.y(), m) &&
                !Rect{l.cx, l.cy, l.cx + l.stalls * kCarPitch, l.cy + l.rows * kRowPitch}.contains(t.x(), t.y(), m);
    for (const auto& o : l.trees) free = free && (o.head<2>() - t.head<2>()).norm() > o.z() + t.z() + 1.0;
    if (free) l.trees.push_back(t);
  }
  if (uni(rng) < 0.6) {
    for (int attempt = 0; attempt < 100; ++attempt) {
      const Eigen::Vector3d p(between(-kHalfX + 8, kHalfX - 8), between(-kHalfY + 8, kHalfY - 8), between(4.0, 7.0));
      bool free = !l.garage().contains(p.x(), p.y(), p.z()) && !l.block.contains(p.x(), p.y(), p.z());
      for (const auto& t : l.trees) free = free && (t.head<2>() - p.head<2>()).norm() > t.z() + p.z();
      if (free) {
        l.pile = p;
        break;
      }
    }
  }
  return l;
}

/// Samples one date of \p l.
class Sampler {
 public:
  Sampler(const Layout& l, const RepetitiveSiteOptions& o, int date, std::uint32_t seed)
      : l_(l), o_(o), date_(date), rng_(seed), noise_(0.0, o.noise) {}

  void run(PointCloud& cloud, std::vector<std::uint8_t>& changed) {
    cloud_ = &cloud;
    changed_ = &changed;
    groundAndRubble();
    garage();
    cars();
    block();
    trees();
  }

 private:
  double uni() { return uni_(rng_); }
  std::size_t count(double area) {
    const double n = area / (o_.spacing * o_.spacing);
    // Stochastic rounding keeps small faces (a slab edge, a car's side) sampled at the right density.
    return std::size_t(n) + (uni() < n - std::floor(n));
  }
  void add(const Eigen::Vector3d& p, const Eigen::Vector3d& n, bool changed, double extra_noise = 0.0) {
    const Eigen::Vector3d q = p + (noise_(rng_) * (1.0 + extra_noise / o_.noise)) * n;
    cloud_->points.push_back(q.cast<float>());
    changed_->push_back(changed);
  }
  /// A parallelogram corner + s u + t v, s, t in [0, 1], with the normal u x v (normalised).
  template <class Keep>
  void face(const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v, bool changed, Keep keep) {
    const Eigen::Vector3d n = u.cross(v).normalized();
    for (std::size_t k = 0, m = count(u.cross(v).norm()); k < m; ++k) {
      const double s = uni(), t = uni();
      const Eigen::Vector3d p = corner + s * u + t * v;
      if (keep(p)) add(p, n, changed);
    }
  }
  void face(const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v, bool changed) {
    face(corner, u, v, changed, [](const Eigen::Vector3d&) { return true; });
  }
  /// A box's four sides and top, from z0 to z1.
  void box(const Rect& r, double z0, double z1, bool changed) {
    const double w = r.x1 - r.x0, d = r.y1 - r.y0, h = z1 - z0;
    face({r.x0, r.y0, z1}, {w, 0, 0}, {0, d, 0}, changed);
    face({r.x0, r.y0, z0}, {0, 0, h}, {w, 0, 0}, changed);
    face({r.x1, r.y0, z0}, {0, 0, h}, {0, d, 0}, changed);
    face({r.x1, r.y1, z0}, {0, 0, h}, {-w, 0, 0}, changed);
    face({r.x0, r.y1, z0}, {0, 0, h}, {0, -d, 0}, changed);
  }

  double ground(double x, double y) const { return l_.flat ? 0.0 : undulating(x, y); }

  void groundAndRubble() {
    const Rect demolished = l_.demolished(), site = l_.site;
    for (std::size_t k = 0, n = count((site.x1 - site.x0) * (site.y1 - site.y0)); k < n; ++k) {
      const double x = site.x0 + (site.x1 - site.x0) * uni(), y = site.y0 + (site.y1 - site.y0) * uni();
      if (l_.block.contains(x, y)) continue;
      bool under_car = false, car_changed = false;
      for (int r = 0; r < l_.rows; ++r)
        for (int s = 0; s < l_.stalls; ++s)
          if (l_.car(r, s).contains(x, y)) {
            const std::size_t i = std::size_t(r * l_.stalls + s);
            under_car = l_.occupied[date_][i];
            car_changed = l_.occupied[0][i] != l_.occupied[1][i];
          }
      if (under_car) continue;
      double z = ground(x, y);
      bool changed = car_changed;
      const double heap = rubble(demolished, x, y), pile = pileHeight(l_.pile, x, y);
      if (heap > 0.05 || pile > 0.05) changed = true;
      if (date_ == 1) z += heap + pile;
      add({x, y, z}, Eigen::Vector3d::UnitZ(), changed);
    }
  }

  void garage() {
    const Rect g = l_.garage();
    if (l_.walls) {
      // Every partition a thin sheet (one surface: a wall's two faces closer than the planes' voxel would
      // be fitted as one between them), and the back wall's outer face; open to the sky.
      const double h = l_.storeys * kStorey, base = ground(g.x0, g.y0), d = g.y1 - g.y0;
      for (int i = 0; i <= l_.nx; ++i) face({g.x0 + i * l_.bay, g.y0, base}, {0, 0, h}, {0, d, 0}, false);
      face({g.x1, g.y1, base}, {0, 0, h}, {g.x0 - g.x1, 0, 0}, false);
      return;
    }
    for (int k = 1; k <= l_.storeys; ++k) {
      const double top = ground(g.x0, g.y0) + k * kStorey;
      for (int side = 0; side < 2; ++side) {
        // Deck and underside, bay by bay, so that a demolished strip goes with its own slab.
        for (int i = 0; i < l_.nx; ++i) {
          const bool demolished = i < l_.demolished_strips;
          if (demolished && date_ == 1) continue;
          const double x0 = g.x0 + i * l_.bay;
          if (side == 0) face({x0, g.y0, top}, {l_.bay, 0, 0}, {0, g.y1 - g.y0, 0}, demolished);
          else face({x0, g.y1, top - kSlab}, {l_.bay, 0, 0}, {0, g.y0 - g.y1, 0}, demolished);
          // The slab's edges, 0.3 m high, on the outer faces of this strip.
          face({x0, g.y0, top - kSlab}, {0, 0, kSlab}, {l_.bay, 0, 0}, demolished);
          face({x0 + l_.bay, g.y1, top - kSlab}, {0, 0, kSlab}, {-l_.bay, 0, 0}, demolished);
          // The west end: strip 0's, or in date 2 the first standing strip's, newly exposed.
          if (i == 0) face({x0, g.y1, top - kSlab}, {0, 0, kSlab}, {0, g.y0 - g.y1, 0}, demolished);
          else if (date_ == 1 && i == l_.demolished_strips)
            face({x0, g.y1, top - kSlab}, {0, 0, kSlab}, {0, g.y0 - g.y1, 0}, true);
          if (i == l_.nx - 1) face({x0 + l_.bay, g.y0, top - kSlab}, {0, 0, kSlab}, {0, g.y1 - g.y0, 0}, demolished);
        }
      }
    }
    const double height = l_.storeys * kStorey;
    for (int i = 0; i <= l_.nx; ++i)
      for (int j = 0; j <= l_.ny; ++j) {
        const double x = g.x0 + i * l_.bay, y = g.y0 + j * l_.bay;
        // A column stands while a bay beside it stands.
        const bool demolished = i < l_.demolished_strips || l_.demolished_strips == l_.nx;
        if (demolished && date_ == 1) continue;
        const double base = ground(x, y);
        const Rect c{x - 0.5 * kColumn, y - 0.5 * kColumn, x + 0.5 * kColumn, y + 0.5 * kColumn};
        const double w = kColumn, h = height - kSlab;
        face({c.x0, c.y0, base}, {0, 0, h}, {w, 0, 0}, demolished);
        face({c.x1, c.y0, base}, {0, 0, h}, {0, w, 0}, demolished);
        face({c.x1, c.y1, base}, {0, 0, h}, {-w, 0, 0}, demolished);
        face({c.x0, c.y1, base}, {0, 0, h}, {0, -w, 0}, demolished);
      }
  }

  void cars() {
    for (int r = 0; r < l_.rows; ++r)
      for (int s = 0; s < l_.stalls; ++s) {
        const std::size_t i = std::size_t(r * l_.stalls + s);
        if (!l_.occupied[date_][i]) continue;
        const bool changed = l_.occupied[0][i] != l_.occupied[1][i];
        const Rect c = l_.car(r, s);
        const double base = ground(c.x0, c.y0);
        box(c, base + 0.2, base + 1.0, changed);
        box({c.x0 + 1.0, c.y0 + 0.1, c.x1 - 1.0, c.y1 - 0.1}, base + 1.0, base + 1.5, changed);
      }
  }

  void block() {
    const Rect& b = l_.block;
    const double base = ground(b.x0, b.y0), h = l_.block_height;
    const double p = l_.window_pitch;
    // Windows 1.4 x 1.4 m on every storey, every pitch metres, set 0.25 m back.
    auto window = [&](double along, double z) {
      const double a = std::fmod(along, p), level = std::fmod(z - base, kStorey);
      return a > 0.5 * (p - 1.4) && a < 0.5 * (p + 1.4) && level > 0.8 && level < 2.2 && z - base < h - 1.0;
    };
    const double w = b.x1 - b.x0, d = b.y1 - b.y0;
    face({b.x0, b.y0, base + h}, {w, 0, 0}, {0, d, 0}, false);
    face({b.x0, b.y0, base}, {0, 0, h}, {w, 0, 0}, false, [&](const Eigen::Vector3d& q) { return !window(q.x() - b.x0, q.z()); });
    face({b.x1, b.y1, base}, {0, 0, h}, {-w, 0, 0}, false, [&](const Eigen::Vector3d& q) { return !window(b.x1 - q.x(), q.z()); });
    face({b.x0, b.y0 + 0.25, base}, {0, 0, h}, {w, 0, 0}, false, [&](const Eigen::Vector3d& q) { return window(q.x() - b.x0, q.z()); });
    face({b.x1, b.y1 - 0.25, base}, {0, 0, h}, {-w, 0, 0}, false, [&](const Eigen::Vector3d& q) { return window(b.x1 - q.x(), q.z()); });
    face({b.x1, b.y0, base}, {0, 0, h}, {0, d, 0}, false);
    face({b.x0, b.y1, base}, {0, 0, h}, {0, -d, 0}, false);
  }

  void trees() {
    for (const Eigen::Vector3d& t : l_.trees) {
      const double base = ground(t.x(), t.y()), r = t.z(), trunk = 0.2, crown = base + 2.5 + r;
      for (std::size_t k = 0, n = count(2.0 * M_PI * trunk * 2.5); k < n; ++k) {
        const double a = 2.0 * M_PI * uni();
        const Eigen::Vector3d nrm(std::cos(a), std::sin(a), 0.0);
        add(Eigen::Vector3d(t.x(), t.y(), base + 2.5 * uni()) + trunk * nrm, nrm, false);
      }
      // A crown is a rough shell: leaves scatter 25 cm about it and sway between the dates.
      for (std::size_t k = 0, n = count(4.0 * M_PI * r * r); k < n; ++k) {
        const Eigen::Vector3d nrm = Eigen::Vector3d(noise_(rng_), noise_(rng_), noise_(rng_)).normalized();
        add(Eigen::Vector3d(t.x(), t.y(), crown) + r * nrm, nrm, false, 0.25);
      }
    }
  }

  const Layout& l_;
  const RepetitiveSiteOptions& o_;
  int date_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> uni_{0.0, 1.0};
  std::normal_distribution<double> noise_;
  PointCloud* cloud_ = nullptr;
  std::vector<std::uint8_t>* changed_ = nullptr;
};

}  // namespace

RepetitivePair makeRepetitivePair(const RepetitiveSiteOptions& o) {
  RepetitivePair pair;
  std::mt19937 rng(o.seed * 7919u + 17u);
  Layout layout;
  for (int attempt = 0; attempt < 100; ++attempt) {
    layout = o.periodic_bays > 0 ? periodicLayout(o) : drawLayout(rng, o);
    pair = RepetitivePair{};
    pair.reference.shift = pair.target.shift = o.origin;
    Sampler(layout, o, 0, o.seed * 2u + 1u).run(pair.reference, pair.reference_changed);
    Sampler(layout, o, 1, o.seed * 2u + 2u).run(pair.target, pair.target_changed);
    std::size_t changed = 0;
    for (auto c : pair.reference_changed) changed += c;
    for (auto c : pair.target_changed) changed += c;
    pair.changed_fraction = double(changed) / double(pair.reference.size() + pair.target.size());
    if (o.periodic_bays > 0 || (pair.changed_fraction >= o.min_changed && pair.changed_fraction <= o.max_changed)) break;
  }
  std::ostringstream s;
  s.precision(3);
  s << "seed " << o.seed << ": garage " << layout.nx << "x" << layout.ny << " bays of " << o.bay << " m, "
    << layout.storeys << " storeys, " << layout.demolished_strips << " strips demolished; " << layout.rows << "x"
    << layout.stalls << " stalls; facade " << (layout.block.x1 - layout.block.x0) << " m, windows every "
    << layout.window_pitch << " m; " << layout.trees.size() << " trees" << (layout.pile.z() > 0 ? "; a new stockpile" : "")
    << "; " << 100.0 * pair.changed_fraction << "% changed";

  // The GPS displacement: up to max_offset (mostly horizontal) and max_rotation (mostly yaw).
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double heading = 2.0 * M_PI * uni(rng), dz = (2.0 * uni(rng) - 1.0) * std::min(2.0, 0.2 * o.max_offset);
  const double horizontal = std::sqrt(std::max(0.0, o.max_offset * o.max_offset - dz * dz)) * std::sqrt(uni(rng));
  const Eigen::Vector3d offset(horizontal * std::cos(heading), horizontal * std::sin(heading), dz);
  Eigen::Vector3d angles(0.4 * (2.0 * uni(rng) - 1.0), 0.4 * (2.0 * uni(rng) - 1.0), 2.0 * uni(rng) - 1.0);
  angles *= o.max_rotation * uni(rng) / std::max(1e-9, angles.norm());
  pair.centre = o.origin;
  const registration::SimilarityTransform gps = displacement(o.origin, offset, angles.x(), angles.y(), angles.z());
  transformGlobal(pair.target, gps);
  pair.truth = gps.inverse();
  s << "; displaced " << offset.transpose() << " m, " << angles.transpose() << " deg";
  pair.layout = s.str();
  return pair;
}

std::function<bool(const Eigen::Vector3d&)> trulyChangedSpace(const RepetitivePair& pair, double cell) {
  const Eigen::Vector3d o = pair.reference.shift;
  const registration::SimilarityTransform local = pair.truth.rebased(pair.target.shift, o);
  auto key = [cell](const Eigen::Vector3d& p) {
    const Eigen::Vector3i q = (p / cell).array().floor().cast<int>();
    return (std::int64_t(q.x() + 100000) << 40) | (std::int64_t(q.y() + 100000) << 20) | std::int64_t(q.z() + 100000);
  };
  auto keys = std::make_shared<std::vector<std::int64_t>>();
  for (std::size_t i = 0; i < pair.reference.size(); ++i)
    if (pair.reference_changed[i]) keys->push_back(key(pair.reference.points[i].cast<double>()));
  for (std::size_t i = 0; i < pair.target.size(); ++i)
    if (pair.target_changed[i]) keys->push_back(key(local(pair.target.points[i].cast<double>())));
  std::sort(keys->begin(), keys->end());
  return [keys, key, cell](const Eigen::Vector3d& p) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          if (std::binary_search(keys->begin(), keys->end(), key(p + cell * Eigen::Vector3d(dx, dy, dz)))) return true;
    return false;
  };
}

}  // namespace volchange::test
