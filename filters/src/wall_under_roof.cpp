#include "wall_under_roof.h"

#include <cmath>
#include <limits>

namespace volchange::detail {

bool underRoofOfOneDate(const PointColumns& own, const PointColumns& other, const Eigen::Vector3f& p, float radius,
                        float band) {
  // Over p by more than the radius: a heap's flank under its own top, sparse on a steep slope, climbs
  // less than that within the cylinder (bench_families seeds 1-3 with the band instead: earthworks F1
  // 0.9328 -> 0.9327 and precision -0.0002 on two seeds, a grown or cut heap's flank and the outliers
  // by it; with half the radius the same; with the radius every earthworks number as without the rule,
  // sparse LiDAR F1 0.9552 / 0.9526 / 0.9406 -> 0.9506 / 0.9474 / 0.9380: the wall's top metre lost).
  const float top = own.highestBelow(p, radius, std::numeric_limits<float>::infinity());
  if (!(top > p.z() + radius) || !(own.highestBelow(p, radius, top) > p.z() + band)) return false;
  // Level: steeper than 60 degrees is a wall, as kVertical in point_verdict.cpp.
  const auto roof = own.surfaceInCylinder(p, 2.0f * radius, top - band, top + band);
  if (!roof.planar || std::abs(roof.normal.z()) < 0.5f) return false;
  // The other date holds nothing over p (the building razed, or not built yet). Asking only for no level
  // plane of it at the roof's height let a crown through (its cap, swayed by decimetres, a level plane
  // of a few points at another height on each date): earthworks seed 4, 7 crown points. Seeds 1-3: LiDAR
  // precision 0.9695 / 0.9707 -> 0.9701 / 0.9710 (seeds 1, 2), yard outliers flagged 0.1295 / 0.1028 /
  // 0.0883 -> 0.1284 / 0.1017 / 0.0875, every F1 equal or up.
  return !std::isfinite(other.lowestAbove(p, radius, p.z() + band));
}

}  // namespace volchange::detail
