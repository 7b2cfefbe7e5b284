#pragma once
// Per-date occlusion holes: spheres around surface points inside which the date has no points, as where
// dense matching failed. Some sit at the foot of a facade behind a tree, the rest are spread over the
// surface with roofs (flat, texture-poor) twice as likely and a third at facade feet (seen obliquely,
// in shadow). Their disc areas add up to about hole_fraction of the date's visible area.

#include "surface_sampler.h"

#include <Eigen/Core>

#include <vector>

namespace volchange::scene::detail {

struct Hole {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

class OcclusionHoles {
 public:
  OcclusionHoles(const SurfaceSampler& sampler, const SiteLayout& layout, double hole_fraction, bool vegetation,
                 std::uint64_t seed, int date);
  bool contains(const Eigen::Vector3d& p) const;

 private:
  void index();

  std::vector<Hole> holes_;
  // A 2D bucket grid over the holes' footprints: a point looks only at the holes of its cell.
  Eigen::Vector2d grid_min_ = Eigen::Vector2d::Zero();
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<std::uint32_t>> cells_;
};

}  // namespace volchange::scene::detail
