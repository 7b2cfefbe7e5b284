#pragma once
// Uniform random areal sampling of what a UAV sees of the site at one date: every piece of surface
// (box faces, ground, heap sides and tops, trunks, crowns) is sampled at its own density, and a sample
// is kept only where it lies on the visible surface (not on a face shared by two solids, not under the
// ground, not on ground shaded by a crown).

#include "random_stream.h"
#include "site_layout.h"
#include "visible_surface.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace volchange::scene::detail {

enum class PieceKind : std::uint8_t { BoxTop, BoxSide, Ground, HeapSide, HeapTop, Trunk, Crown };

struct SurfacePiece {
  PieceKind kind = PieceKind::Ground;
  PointClass point_class = PointClass::Ground;
  std::uint64_t key = 0;   ///< random-stream key, the same at every date for the same piece
  double area = 0.0;       ///< area the candidates are drawn over, m^2
  double density = 1.0;    ///< relative to the roofs' density
  Box box;                 ///< BoxTop, BoxSide
  int axis = 0, sign = 1;  ///< BoxSide: the face's outward normal is sign * e_axis
  Heap heap;               ///< HeapSide, HeapTop
  Tree tree;               ///< Trunk, Crown
  Eigen::Vector3d sway = Eigen::Vector3d::Zero();  ///< Crown: this date's wind displacement at the top
};

struct SurfaceSample {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  bool kept = false;  ///< false: rejected by the areal sampler or not visible
};

class SurfaceSampler {
 public:
  /// \p vegetation false leaves the trees out (and the ground under them in).
  SurfaceSampler(const SiteLayout& layout, const VisibleSurface& surface, bool vegetation, double facade_density,
                 std::uint64_t seed, int date, double crown_sway);

  const std::vector<SurfacePiece>& pieces() const { return pieces_; }
  /// One candidate on \p piece; kept says whether it is on the visible surface.
  SurfaceSample sample(const SurfacePiece& piece, RandomStream& rng) const;
  /// A visible surface point drawn over all pieces by area times \p weight(piece) (0 skips a piece),
  /// among those \p accept(sample) takes; kept is false if none was found.
  template <typename Weight, typename Accept>
  SurfaceSample randomVisiblePoint(RandomStream& rng, const Weight& weight, const Accept& accept) const;
  /// Sum over pieces of area * visible fraction (estimated with about \p trials candidates), each
  /// times its relative density when \p by_density: the expected point count per unit density.
  double visibleArea(RandomStream& rng, int trials, bool by_density) const;


 private:
  bool isVisible(const SurfacePiece& piece, const SurfaceSample& s) const;

  const SiteLayout& layout_;
  const VisibleSurface& surface_;
  bool vegetation_;
  std::vector<SurfacePiece> pieces_;
};

template <typename Weight, typename Accept>
SurfaceSample SurfaceSampler::randomVisiblePoint(RandomStream& rng, const Weight& weight, const Accept& accept) const {
  std::vector<double> cumulative;
  cumulative.reserve(pieces_.size());
  double total = 0.0;
  for (const SurfacePiece& p : pieces_) cumulative.push_back(total += p.area * weight(p));
  if (total <= 0.0) return {};
  for (int attempt = 0; attempt < 10000; ++attempt) {
    const double u = rng.uniform(0.0, total);
    const auto i = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const SurfaceSample s = sample(pieces_[std::min(i, pieces_.size() - 1)], rng);
    if (s.kept && accept(s)) return s;
  }
  return {};
}

}  // namespace volchange::scene::detail
