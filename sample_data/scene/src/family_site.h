#pragma once
// What a scene family hands the shared survey code (family_scene.cpp): its layout over two dates
// (dates 0 and 1 of each solid's first_date / gone_date), each date's terrain, and the sensor.
// One file per family builds it (yard_site.cpp, airborne_site.cpp, earthworks_site.cpp, facade_site.cpp).

#include "random_stream.h"
#include "site_layout.h"

#include <volchange/scene/family_scene.h>

#include <Eigen/Core>

namespace volchange::scene::detail {

struct FamilySite {
  SiteLayout layout;        ///< solids of both dates; layout.terrain is date 0's ground
  Terrain after_terrain;    ///< date 1's ground (an excavation dug)
  double spacing = 0.2;     ///< the first date's default point spacing (FamilyOptions::point_spacing 0)
  double noise_sigma = 0.02;
  double facade_density = 0.7;  ///< point density on walls relative to roofs and ground
  double crown_sway = 0.15;
  /// Turns the layout's frame into the site frame (a facade built lying down is stood up).
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
};

/// \p rng draws the family's geometry (a stream of its own of the seed): the same seed, the same site.
FamilySite makeYardSite(RandomStream& rng);
FamilySite makeAirborneSite(RandomStream& rng);
FamilySite makeEarthworksSite(RandomStream& rng);
FamilySite makeFacadeSite(RandomStream& rng);

/// Helpers shared by the families' builders.
/// A site with no solids yet and a sensor whose spacing, then noise, are drawn from \p rng in those ranges.
FamilySite sensor(RandomStream& rng, double spacing_min, double spacing_max, double noise_min, double noise_max,
                  double facade_density, double crown_sway);
/// Adds a box of \p kind present on the dates [first, gone) and returns its id.
int addBox(SiteLayout& layout, const Eigen::Vector3d& min, const Eigen::Vector3d& max, PointClass kind, int first,
           int gone);
/// Adds phase \p pile of a stockpile (a truncated cone on the flat pad) present on the dates [first, gone).
void addHeap(SiteLayout& layout, const Eigen::Vector2d& centre, double base_radius, double top_radius, double height,
             int pile, int first, int gone);
/// Adds a tree standing on \p layout.terrain.
void addTree(SiteLayout& layout, double x, double y, double trunk_radius, double crown_z, double crown_radius,
             double crown_half_height);
/// Sets the extent, the radius and a flat pad [pad_min, pad_max] blending into undulation of \p scale.
void setGround(SiteLayout& layout, const Eigen::Vector2d& extent_min, const Eigen::Vector2d& extent_max,
               const Eigen::Vector2d& pad_min, const Eigen::Vector2d& pad_max, double blend, double scale);

}  // namespace volchange::scene::detail
