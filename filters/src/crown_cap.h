#pragma once
// A crown's cap is no displaced plane: from the air a tree's crown looks like a plane of a few points
// that sways by decimetres between the dates; a surface that really moved is as smooth after as before.

#include "point_columns.h"

namespace volchange::detail {

/// Whether both dates' surfaces near a point (\p other_near: the other date's within the surface
/// distance, \p own_near: the point's own date's) are rougher than two robust deviations of the stable
/// spread, half of \p plane_distance (RMS off their planes): a swaying crown, whose standing off the other
/// date's plane is no change. Not change for the volumes, and not stable either: a fit that keeps the
/// crowns slides with them, so the alignment's change mask switches the rule off (PointRule::CrownCap).
bool roughOnBothDates(const PointColumns::LocalSurface& other_near, const PointColumns::LocalSurface& own_near,
                      float plane_distance);

}  // namespace volchange::detail
