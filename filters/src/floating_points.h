#pragma once
// Outliers are never change: the points of one date that stand apart from the rest of their own date's
// cloud (a lone point, a cluster of outliers floating off a surface) are neither removed nor added,
// whatever the other date holds there.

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

}  // namespace volchange::detail
