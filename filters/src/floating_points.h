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

}  // namespace volchange::detail
