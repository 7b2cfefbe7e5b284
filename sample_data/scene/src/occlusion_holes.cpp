#include "occlusion_holes.h"

#include <cmath>

namespace volchange::scene::detail {

namespace {
constexpr std::uint64_t kHoleStream = 0x686f6c65ULL;
}

OcclusionHoles::OcclusionHoles(const SurfaceSampler& sampler, const SiteLayout& layout, double hole_fraction,
                               bool vegetation, std::uint64_t seed, int date) {
  if (hole_fraction <= 0.0) return;
  RandomStream rng(seed, {kHoleStream, static_cast<std::uint64_t>(date)});
  const double s = layout.terrain.scale;
  const double target = hole_fraction * sampler.visibleArea(rng, 4000, false);
  double covered = 0.0;
  auto add = [&](const Eigen::Vector3d& centre, double radius) {
    holes_.push_back({centre, radius});
    covered += M_PI * radius * radius;
  };
  if (vegetation) {
    for (const Tree& t : layout.trees) {
      for (const SurfacePiece& piece : sampler.pieces()) {
        if (piece.kind != PieceKind::BoxSide) continue;
        const Box& b = piece.box;
        Eigen::Vector3d foot(0.0, 0.0, t.base.z() + 1.2 * s);
        foot[piece.axis] = piece.sign > 0 ? b.max[piece.axis] : b.min[piece.axis];
        const int other = 1 - piece.axis;
        foot[other] = std::clamp(t.base[other], b.min[other], b.max[other]);
        const double gap = (t.base[piece.axis] - foot[piece.axis]) * piece.sign;  // > 0: the tree faces the wall
        if (gap > 0.0 && gap < 4.5 * s && foot.z() > b.min.z() && foot.z() < b.max.z())
          add(foot, rng.uniform(1.5, 2.2) * s);
      }
    }
  }
  const auto anywhere = [](const SurfacePiece& p) { return p.kind == PieceKind::BoxTop ? 2.0 : 1.0; };
  const auto facades = [](const SurfacePiece& p) { return p.kind == PieceKind::BoxSide ? 1.0 : 0.0; };
  const Terrain& terrain = layout.terrain;
  const auto at_foot = [&](const SurfaceSample& x) { return x.point.z() - terrain.height(x.point.x(), x.point.y()) < 2.5 * s; };
  const auto any = [](const SurfaceSample&) { return true; };
  while (covered < target && holes_.size() < 100000) {
    const bool foot = rng.uniform() < 1.0 / 3.0;
    const SurfaceSample c = foot ? sampler.randomVisiblePoint(rng, facades, at_foot) : sampler.randomVisiblePoint(rng, anywhere, any);
    const double radius = rng.uniform(0.6, 2.0) * s;
    if (c.kept) add(c.point, radius);
    else if (!foot) break;  // nothing visible at all
  }
}

bool OcclusionHoles::contains(const Eigen::Vector3d& p) const {
  for (const Hole& h : holes_)
    if ((p - h.centre).squaredNorm() < h.radius * h.radius) return true;
  return false;
}

}  // namespace volchange::scene::detail
