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
  index();
}

void OcclusionHoles::index() {
  if (holes_.empty()) return;
  Eigen::Vector2d lo = holes_.front().centre.head<2>(), hi = lo;
  double r_max = 0.0;
  for (const Hole& h : holes_) {
    lo = lo.cwiseMin(h.centre.head<2>() - Eigen::Vector2d::Constant(h.radius));
    hi = hi.cwiseMax(h.centre.head<2>() + Eigen::Vector2d::Constant(h.radius));
    r_max = std::max(r_max, h.radius);
  }
  grid_min_ = lo;
  cell_ = std::max(2.0 * r_max, 1e-3);
  nx_ = static_cast<int>((hi.x() - lo.x()) / cell_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / cell_) + 1;
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (std::size_t k = 0; k < holes_.size(); ++k) {
    const Hole& h = holes_[k];
    const int i0 = static_cast<int>((h.centre.x() - h.radius - lo.x()) / cell_);
    const int i1 = std::min(nx_ - 1, static_cast<int>((h.centre.x() + h.radius - lo.x()) / cell_));
    const int j0 = static_cast<int>((h.centre.y() - h.radius - lo.y()) / cell_);
    const int j1 = std::min(ny_ - 1, static_cast<int>((h.centre.y() + h.radius - lo.y()) / cell_));
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) cells_[static_cast<std::size_t>(i) * ny_ + j].push_back(static_cast<std::uint32_t>(k));
  }
}

bool OcclusionHoles::contains(const Eigen::Vector3d& p) const {
  if (cells_.empty()) return false;
  const double fx = (p.x() - grid_min_.x()) / cell_, fy = (p.y() - grid_min_.y()) / cell_;
  if (fx < 0.0 || fy < 0.0 || fx >= nx_ || fy >= ny_) return false;
  for (const std::uint32_t k : cells_[static_cast<std::size_t>(fx) * ny_ + static_cast<std::size_t>(fy)]) {
    const Hole& h = holes_[k];
    if ((p - h.centre).squaredNorm() < h.radius * h.radius) return true;
  }
  return false;
}

}  // namespace volchange::scene::detail
