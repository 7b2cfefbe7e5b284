#include "wall_under_roof.h"

#include <cmath>
#include <limits>

namespace volchange::detail {

bool underRoofOfOneDate(const PointColumns& own, const PointColumns& other, const Eigen::Vector3f& p, float radius,
                        float band) {
  const float top = own.highestBelow(p, radius, std::numeric_limits<float>::infinity());
  if (!(top > p.z() + band) || !(own.highestBelow(p, radius, top) > p.z() + band)) return false;
  // Level: steeper than 60 degrees is a wall, as kVertical in point_verdict.cpp.
  const auto level = [](const PointColumns::LocalSurface& s) { return s.planar && std::abs(s.normal.z()) >= 0.5f; };
  if (!level(own.surfaceInCylinder(p, 2.0f * radius, top - band, top + band))) return false;
  return !level(other.surfaceInCylinder(p, 2.0f * radius, top - band, top + band));
}

}  // namespace volchange::detail
