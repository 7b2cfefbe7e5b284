#pragma once
// The true (noise-free) visible surface of one date: the boundary of the union of the earth, the boxes
// and the heaps. Because that union is a height field (site_layout.h), a point is inside it iff it lies
// below the top height H(x, y), and its distance to the surface is
//  - from outside: the distance to the union, i.e. the smallest distance to any one solid;
//  - from inside: the distance to the air, which is the union of the air columns over the cells of the
//    rectilinear grid cut by every box edge (each cell has one top: a box top or the ground) and over
//    each heap's base disc.
// Both are exact on the pad, where everything that changes stands; off the pad the terrain distance is
// the vertical gap times the cosine of the slope (first order in the slope, which stays under 0.35).

#include "site_layout.h"

#include <Eigen/Core>

#include <vector>

namespace volchange::scene::detail {

class VisibleSurface {
 public:
  VisibleSurface(const Terrain& terrain, SiteState state);

  /// H(x, y): the highest solid at (x, y) (box footprints closed).
  double topHeight(double x, double y) const { return topHeight(x, y, terrain_.height(x, y)); }
  /// The same when the ground height there is known (the terrain is the costly part).
  double topHeight(double x, double y, double ground) const;
  bool isInside(const Eigen::Vector3d& p) const { return p.z() < topHeight(p.x(), p.y()); }
  /// min(distance from p to the visible surface, cap): exact below cap, cheaper for a small cap.
  double distance(const Eigen::Vector3d& p, double cap) const;

  const SiteState& state() const { return state_; }
  const Terrain& terrain() const { return terrain_; }

 private:
  double distanceFromOutside(const Eigen::Vector3d& p, double ground, double cap) const;
  double distanceFromInside(const Eigen::Vector3d& p, double cap) const;

  Terrain terrain_;
  SiteState state_;
  std::vector<double> xs_, ys_;  // grid lines, with +-infinity at both ends
  std::vector<double> cell_top_; // (xs_.size() - 1) * (ys_.size() - 1); NaN: the ground
};

}  // namespace volchange::scene::detail
