#include "surface_sampler.h"

#include <cmath>

namespace volchange::scene::detail {

namespace {
constexpr double kEps = 1e-6;

std::uint64_t pieceKey(PieceKind kind, int item, int face) {
  return (static_cast<std::uint64_t>(kind) << 40) | (static_cast<std::uint64_t>(item) << 8) |
         static_cast<std::uint64_t>(face);
}

/// Knud Thomsen's approximation (1% at worst): a crown is a noisy blob, its area need not be exact.
double ellipsoidArea(const Eigen::Vector3d& r) {
  const double p = 1.6075;
  const double a = std::pow(r.x(), p), b = std::pow(r.y(), p), c = std::pow(r.z(), p);
  return 4.0 * M_PI * std::pow((a * b + a * c + b * c) / 3.0, 1.0 / p);
}

double trunkTop(const Tree& t) { return t.crown_centre.z() - 0.7 * t.crown_radii.z(); }
}  // namespace

SurfaceSampler::SurfaceSampler(const SiteLayout& layout, const VisibleSurface& surface, bool vegetation,
                               double facade_density, std::uint64_t seed, int date, double crown_sway)
    : layout_(layout), surface_(surface), vegetation_(vegetation) {
  const Terrain& terrain = surface.terrain();
  {
    SurfacePiece ground;
    ground.kind = PieceKind::Ground;
    ground.point_class = PointClass::Ground;
    ground.key = pieceKey(PieceKind::Ground, 0, 0);
    const Eigen::Vector2d e = layout.extent_max - layout.extent_min;
    ground.area = e.x() * e.y() * std::sqrt(1.0 + terrain.maxSlope() * terrain.maxSlope());
    pieces_.push_back(ground);
  }
  for (const Box& b : surface.state().boxes) {
    SurfacePiece top;
    top.kind = PieceKind::BoxTop;
    top.point_class = b.kind;
    top.key = pieceKey(PieceKind::BoxTop, b.id, 0);
    top.box = b;
    top.area = (b.max.x() - b.min.x()) * (b.max.y() - b.min.y());
    pieces_.push_back(top);
    for (int axis = 0; axis < 2; ++axis) {
      for (int sign : {-1, 1}) {
        SurfacePiece side = top;
        side.kind = PieceKind::BoxSide;
        side.key = pieceKey(PieceKind::BoxSide, b.id, 2 * axis + (sign > 0 ? 1 : 0));
        side.axis = axis;
        side.sign = sign;
        side.density = facade_density;
        side.area = (b.max[1 - axis] - b.min[1 - axis]) * (b.max.z() - b.min.z());
        pieces_.push_back(side);
      }
    }
  }
  for (const Heap& h : surface.state().heaps) {
    SurfacePiece side;
    side.kind = PieceKind::HeapSide;
    side.point_class = PointClass::Rubble;
    side.key = pieceKey(PieceKind::HeapSide, h.id, 0);
    side.heap = h;
    // Candidates over the base circle's full slant band; the sampler keeps r(t)/R of them.
    side.area = 2.0 * M_PI * h.base_radius * std::hypot(h.base_radius - h.top_radius, h.height);
    pieces_.push_back(side);
    SurfacePiece top = side;
    top.kind = PieceKind::HeapTop;
    top.key = pieceKey(PieceKind::HeapTop, h.id, 0);
    top.area = M_PI * h.top_radius * h.top_radius;
    pieces_.push_back(top);
  }
  if (vegetation) {
    for (std::size_t i = 0; i < layout.trees.size(); ++i) {
      const Tree& t = layout.trees[i];
      SurfacePiece trunk;
      trunk.kind = PieceKind::Trunk;
      trunk.point_class = PointClass::Vegetation;
      trunk.key = pieceKey(PieceKind::Trunk, static_cast<int>(i), 0);
      trunk.tree = t;
      trunk.density = facade_density;
      trunk.area = 2.0 * M_PI * t.trunk_radius * (trunkTop(t) - t.base.z() + 0.5 * layout.terrain.scale);
      pieces_.push_back(trunk);
      SurfacePiece crown = trunk;
      crown.kind = PieceKind::Crown;
      crown.key = pieceKey(PieceKind::Crown, static_cast<int>(i), 0);
      crown.density = 1.0;
      crown.area = ellipsoidArea(t.crown_radii);
      // Wind: a horizontal sway of its own at every date.
      RandomStream wind(seed, {0x77696e64ULL, static_cast<std::uint64_t>(date), i});
      const double a = wind.uniform(0.0, 2.0 * M_PI);
      crown.sway = crown_sway * wind.uniform(0.2, 1.0) * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
      pieces_.push_back(crown);
    }
  }
}

SurfaceSample SurfaceSampler::sample(const SurfacePiece& piece, RandomStream& rng) const {
  SurfaceSample s;
  s.kept = true;
  const Terrain& terrain = surface_.terrain();
  switch (piece.kind) {
    case PieceKind::Ground: {
      const double x = rng.uniform(layout_.extent_min.x(), layout_.extent_max.x());
      const double y = rng.uniform(layout_.extent_min.y(), layout_.extent_max.y());
      const double accept = rng.uniform();
      Eigen::Vector2d g;
      s.point = Eigen::Vector3d(x, y, terrain.height(x, y, &g));
      const double slope_max = terrain.maxSlope();
      s.kept = accept * std::sqrt(1.0 + slope_max * slope_max) < std::sqrt(1.0 + g.squaredNorm());
      s.normal = Eigen::Vector3d(-g.x(), -g.y(), 1.0).normalized();
      break;
    }
    case PieceKind::BoxTop: {
      const Box& b = piece.box;
      s.point = Eigen::Vector3d(rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()), b.max.z());
      break;
    }
    case PieceKind::BoxSide: {
      const Box& b = piece.box;
      const int other = 1 - piece.axis;
      s.point[piece.axis] = piece.sign > 0 ? b.max[piece.axis] : b.min[piece.axis];
      s.point[other] = rng.uniform(b.min[other], b.max[other]);
      s.point.z() = rng.uniform(b.min.z(), b.max.z());
      s.normal = Eigen::Vector3d::Zero();
      s.normal[piece.axis] = piece.sign;
      break;
    }
    case PieceKind::HeapSide: {
      const Heap& h = piece.heap;
      const double t = rng.uniform();
      const double phi = rng.uniform(0.0, 2.0 * M_PI);
      const double r = h.base_radius + t * (h.top_radius - h.base_radius);
      s.kept = rng.uniform() * h.base_radius < r;
      s.point = Eigen::Vector3d(h.centre.x() + r * std::cos(phi), h.centre.y() + r * std::sin(phi), t * h.height);
      const double slant = std::hypot(h.base_radius - h.top_radius, h.height);
      s.normal = Eigen::Vector3d(std::cos(phi) * h.height / slant, std::sin(phi) * h.height / slant,
                                 (h.base_radius - h.top_radius) / slant);
      break;
    }
    case PieceKind::HeapTop: {
      const Heap& h = piece.heap;
      const double r = h.top_radius * std::sqrt(rng.uniform());
      const double phi = rng.uniform(0.0, 2.0 * M_PI);
      s.point = Eigen::Vector3d(h.centre.x() + r * std::cos(phi), h.centre.y() + r * std::sin(phi), h.height);
      break;
    }
    case PieceKind::Trunk: {
      const Tree& t = piece.tree;
      const double phi = rng.uniform(0.0, 2.0 * M_PI);
      s.normal = Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
      s.point = Eigen::Vector3d(t.base.x(), t.base.y(), 0.0) + t.trunk_radius * s.normal;
      s.point.z() = rng.uniform(t.base.z() - 0.5 * layout_.terrain.scale, trunkTop(t));
      break;
    }
    case PieceKind::Crown: {
      const Tree& t = piece.tree;
      const Eigen::Vector3d dir = rng.unitVector();
      // A blob, not a shell: leaves are seen a little inside the envelope, unevenly.
      const double f = 0.85 + 0.15 * rng.uniform() + 0.05 * rng.normal();
      s.point = t.crown_centre + f * t.crown_radii.cwiseProduct(dir);
      s.normal = dir;
      const double rise = (s.point.z() - (t.crown_centre.z() - t.crown_radii.z())) / (2.0 * t.crown_radii.z());
      s.point += std::clamp(rise, 0.0, 1.0) * piece.sway;
      break;
    }
  }
  if (s.kept) s.kept = isVisible(piece, s);
  return s;
}

bool SurfaceSampler::isVisible(const SurfacePiece& piece, const SurfaceSample& s) const {
  const Eigen::Vector3d& p = s.point;
  switch (piece.kind) {
    case PieceKind::Ground:
      if (surface_.topHeight(p.x(), p.y(), p.z()) > p.z() + kEps) return false;
      if (vegetation_)
        for (const Tree& t : layout_.trees)
          if (t.shadesXY(p.x(), p.y())) return false;
      return true;
    case PieceKind::BoxSide: {
      const Eigen::Vector3d out = p + kEps * s.normal;
      return surface_.topHeight(out.x(), out.y()) <= p.z();
    }
    case PieceKind::BoxTop:
    case PieceKind::HeapSide:
    case PieceKind::HeapTop: return surface_.topHeight(p.x(), p.y()) <= p.z() + kEps;
    case PieceKind::Trunk: return p.z() >= surface_.terrain().height(p.x(), p.y());
    case PieceKind::Crown: return true;
  }
  return false;
}

double SurfaceSampler::visibleArea(RandomStream& rng, int trials, bool by_density) const {
  double total_area = 0.0;
  for (const SurfacePiece& p : pieces_) total_area += p.area;
  double weighted = 0.0;
  for (const SurfacePiece& p : pieces_) {
    if (p.area <= 0.0) continue;
    const int n = std::max(32, static_cast<int>(trials * p.area / total_area));
    int kept = 0;
    for (int i = 0; i < n; ++i) kept += sample(p, rng).kept ? 1 : 0;
    weighted += p.area * (by_density ? p.density : 1.0) * kept / n;
  }
  return weighted;
}

}  // namespace volchange::scene::detail
