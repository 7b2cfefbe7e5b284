#pragma once
/// \file
/// Which images to match: the nearest by GPS position, never all pairs (a block of n images has n^2/2
/// pairs, most of which do not overlap).
///
/// \code
///   auto within = volchange::registration::nearestPairsWithin(new_centres, 10);
///   auto across = volchange::registration::nearestPairsAcross(new_centres, old_centres, 10);
/// \endcode

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace volchange::registration {

/// Index pairs (i, j), i < j, each image paired with its \p neighbours nearest (ties by index). Sorted.
std::vector<std::pair<int, int>> nearestPairsWithin(const std::vector<Eigen::Vector3d>& centres, int neighbours);

/// (i, j) with i indexing \p from and j indexing \p to: each image of \p from with its \p neighbours
/// nearest of \p to, and each of \p to with its nearest of \p from, so that no old image is left unmatched
/// when a new date is flown over a part of the old block. Sorted.
std::vector<std::pair<int, int>> nearestPairsAcross(const std::vector<Eigen::Vector3d>& from,
                                                    const std::vector<Eigen::Vector3d>& to, int neighbours);

}  // namespace volchange::registration
