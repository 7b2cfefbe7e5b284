#pragma once
// The site as solids, date by date: the earth (a terrain height field), axis-aligned boxes (storeys,
// slab, parapet, roof housing, the neighbour, a car, a container) and rubble heaps (truncated cones).
// Every solid stands on the earth or on another solid with full support, so the union of a date's
// solids is a height field: everything below the top height H(x, y) is solid. That is what makes the
// visible surface, the inside test and the removed/added volumes exact and simple.
//
// Coordinates are in the site frame: metres, relative to SceneOptions::origin, z up, the flat
// construction pad at z = 0.

#include <volchange/scene/demolition_scene.h>

#include <Eigen/Core>

#include <vector>

namespace volchange::scene::detail {

struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  PointClass kind = PointClass::Building;
  int id = 0;  ///< stable across dates: the same physical block
  int first_date = 0;        ///< present from this date on ...
  int gone_date = kMaxDates; ///< ... until (excluding) this one
  double volume() const { return (max - min).prod(); }
  bool containsXY(double x, double y) const { return x >= min.x() && x <= max.x() && y >= min.y() && y <= max.y(); }
};

/// A truncated cone standing on the flat pad (z = 0).
struct Heap {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double base_radius = 0.0;
  double top_radius = 0.0;
  double height = 0.0;
  int id = 0;    ///< stable across dates
  int pile = 0;  ///< the physical heap this is a phase of (a heap partly taken away is two phases)
  int first_date = 0;
  int gone_date = kMaxDates;
  double volume() const;
  /// Height of the heap's surface at horizontal distance rho from the axis; -inf outside the base.
  double heightAt(double rho) const;
  /// Distance from a point, in the (rho, z) half-plane, to the solid (0 inside).
  double distanceToSolid(double rho, double z) const;
  /// Distance from a point inside the heap to its lateral and top surface (the air side).
  double distanceToSurfaceFromInside(double rho, double z) const;
};

/// A smooth excavation dug into the terrain: depth * (1 - (r / radius)^2)^2 below it within radius
/// (zero slope at the rim and at the bottom; its volume is pi * depth * radius^2 / 3 whatever the
/// ground it is dug into, since the depth adds to the terrain's height).
struct Pit {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 1.0;
  double depth = 0.0;
  double volume() const;
  /// Steepest slope of the pit's profile: 8 / (3 sqrt 3) * depth / radius, at r = radius / sqrt 3.
  double maxSlope() const;
};

/// Gently undulating ground, flat (z = 0) on the construction pad, the undulation blending in outside it.
struct Terrain {
  Eigen::Vector2d pad_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d pad_max = Eigen::Vector2d::Zero();
  double blend = 1.0;      ///< width of the transition from the pad to the undulation, m
  double scale = 1.0;      ///< the scene's scale (undulation wavelengths and amplitude)
  std::vector<Pit> pits;   ///< excavations of this date (the demolition scene has none)
  double height(double x, double y) const;
  /// Height and its exact gradient, in one evaluation.
  double height(double x, double y, Eigen::Vector2d* gradient) const;
  Eigen::Vector2d gradient(double x, double y) const;
  /// Bound on |gradient| over the site, for the areal rejection sampler: the undulation's and the pits'.
  double maxSlope() const;
};

struct Tree {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< trunk foot on the ground
  double trunk_radius = 0.0;
  Eigen::Vector3d crown_centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d crown_radii = Eigen::Vector3d::Zero();
  /// True when (x, y) lies under the crown, where a UAV sees leaves, not ground.
  bool shadesXY(double x, double y) const;
};

/// The solids present at one date.
struct SiteState {
  std::vector<Box> boxes;
  std::vector<Heap> heaps;
};

struct SiteLayout {
  Eigen::Vector2d extent_min = Eigen::Vector2d::Zero();  ///< the surveyed area
  Eigen::Vector2d extent_max = Eigen::Vector2d::Zero();
  double radius = 0.0;  ///< half the extent's diagonal: the lever arm of a small rotation
  Terrain terrain;
  std::vector<Box> boxes;   ///< every box of the schedule, each with its dates
  std::vector<Heap> heaps;  ///< every heap phase of the schedule
  std::vector<Tree> trees;

  SiteState stateAt(int date) const;
};

/// The fixed demolition schedule, scaled by \p scale (see sample_data/README.md for the table).
SiteLayout makeSiteLayout(double scale);

/// Days between survey date i and i + 1 (1-4 weeks, unequal).
int intervalDays(int interval);

struct IntervalVolumes {
  double removed_m3 = 0.0;
  double added_m3 = 0.0;
};
/// Analytic volumes between two dates: whole boxes that went or came, and for each heap the volume
/// difference of its phases (the phases of one pile are nested: same centre, same slope).
IntervalVolumes analyticVolumes(const SiteLayout& layout, int from, int to);

}  // namespace volchange::scene::detail
