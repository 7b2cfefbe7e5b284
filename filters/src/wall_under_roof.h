#pragma once
// Sparse walls are not outliers: on nadir airborne LiDAR a wall is seen by a few points (a tenth of the
// roofs' density or less), each as alone in its neighbourhood as a point floating in free space, but
// it stands under its own date's roof edge.

#include "point_columns.h"

#include <Eigen/Core>

namespace volchange::detail {

/// Whether \p p stands under a roof of its own date (\p own) that the other date (\p other) does not
/// hold: the highest of its own date's points in the vertical cylinder of \p radius about p lies higher
/// than p by more than the radius (steeper than 45 degrees: a wall, not the flank of a heap climbing in
/// the cylinder), the second highest by more than \p band; its own date's points within \p band of the
/// highest make a level plane over a cylinder of twice the radius (a roof whose edge passes over p: p
/// is on that building's wall, or where the wall meets the roof), and the other date holds nothing over
/// p by more than the band in the cylinder (the building razed or new). A point floating in free space
/// has nothing over it; one under a crown has the crown's scatter, no plane, or the other date's crown
/// over it too; a sparse point on a stable solid's flank has the other date's top over it too.
bool underRoofOfOneDate(const PointColumns& own, const PointColumns& other, const Eigen::Vector3f& p, float radius,
                        float band);

}  // namespace volchange::detail
