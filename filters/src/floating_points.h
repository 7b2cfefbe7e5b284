#pragma once
// Outliers are never change: the points of one date that stand apart from the rest of their own date's
// cloud (a lone point, a cluster of outliers floating off a surface) are neither removed nor added,
// whatever the other date holds there.

#include "point_columns.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volchange::detail {

/// Clears the flag of each changed point (\p changed[i] != 0) whose component of \p points (all of them,
/// changed or not, linked when closer than \p link) spans less than \p min_extent along every axis: no
/// surface that small stands apart from everything else in a survey. Returns how many were cleared.
/// The component is explored from each changed point until it spans \p min_extent (then it is a
/// surface's, and so is every point it reached) or runs out: the cost is that of the points near the
/// changed ones. Deterministic.
std::size_t dropFloatingChanges(const std::vector<Eigen::Vector3f>& points, std::vector<std::uint8_t>& changed, float link,
                                float min_extent);

/// Which changed points (\p changed[i] != 0) lie on no surface patch of their own date: among \p points
/// within \p radius of the point (when they are \p min_support or more: fewer say nothing of a patch),
/// no plane through it (within 2 \p tolerance) holds \p min_support of them
/// within \p tolerance (the date's noise). A surface's point, even on an edge or a fold, has a plane
/// through it holding a good share of a disc of its date's points; a point of an outlier cluster (a blob
/// a few decimetres across) or of a swaying crown (volumetric scatter) has none: the planes through it
/// hold a slice of the blob only. Returns a flag per point (1: changed and unsupported), judged on
/// \p threads (0: all cores). Deterministic.
std::vector<std::uint8_t> unsupportedChanges(const std::vector<Eigen::Vector3f>& points, const std::vector<std::uint8_t>& changed,
                                             float radius, float tolerance, std::size_t min_support, int threads);

/// Which changed points (\p changed[i] != 0) float over a level surface of their own date that their
/// own date saw all round under them. Down p's vertical cylinder of \p column_radius, from \p stand_off
/// under p, past at most kSeenThroughSteps points on no plane (the rest of an outlier cluster, a crown's
/// scatter), the first point q on a plane: the points of the cylinder of \p surface_radius about q, from
/// \p surface_radius under q to \p tolerance over it (p's cluster over it would tilt that plane), within
/// \p tolerance of it at q, no steeper than 45 degrees; p stands over it by more than \p stand_off, and
/// p's own date holds a point of that plane (within 2 \p tolerance) within \p column_radius of each of the
/// 8 places \p surface_radius from p's foot on it, along the compass directions. A surface's point hides
/// what lies under it from a view from above (a roof, the ground: nothing of its own date under it), or
/// has its own surface going on under it (a wall: the first point under it lies on the wall), or stands
/// by the edge of what is under it (a wall's foot: the ground on its outer side only); an outlier over
/// the ground or over a car's roof has that ground or roof under it, all round. Returns a flag per
/// point (1: changed and seen through), judged on \p threads (0: all cores). Deterministic.
std::vector<std::uint8_t> seenThroughChanges(const PointColumns& own, const std::vector<Eigen::Vector3f>& points,
                                             const std::vector<std::uint8_t>& changed, float column_radius, float surface_radius,
                                             float stand_off, float tolerance, int threads);
/// Which changed points (\p changed[i] != 0) stand in a knot off their own date's surface: the points of
/// p's own date (\p points, and \p own over them) from \p surface_radius / 2 to 2 \p surface_radius of p (the shell) are fitted with a
/// plane, fitted again on those within \p off_by of it; that plane is a plane (see PointColumns::
/// kPlanarity) no steeper than 45 degrees, p stands off it by more than \p off_by, and every shell point
/// is on it but for a tenth and for p's knot: the points within \p surface_radius of p standing off the
/// plane on p's side, at least PointColumns::kMinPlanePoints of them, filling a volume (PointColumns::
/// kScatter). A surface's point lies on its shell's plane, or its shell holds another face (an edge, a
/// wall's foot: no plane, or too much off it), or the points by it off the plane are faces of their own
/// (a car's cabin over its body: a face or two, no volume); an outlier cluster floating over a surface is
/// a blob filling a volume, the only thing off the surface around it.
/// Returns a flag per point (1: changed and in such a knot), judged on \p threads (0: all cores).
/// Deterministic.
std::vector<std::uint8_t> knotsOffSurface(const PointColumns& own, const std::vector<Eigen::Vector3f>& points,
                                          const std::vector<std::uint8_t>& changed, float surface_radius, float off_by, int threads);

/// How many points on no plane seenThroughChanges walks past down a column.
constexpr int kSeenThroughSteps = 3;

}  // namespace volchange::detail
