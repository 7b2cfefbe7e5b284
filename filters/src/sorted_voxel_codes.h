#pragma once
// Each date's points as Morton codes of the cube's depth-15 voxels, sorted, and what the comparator
// reads off them before it has a tree: the clouds' box, the median voxel count of a depth, the occupied
// voxels of a depth with both dates' counts, a node's points. Every loop over the points runs in fixed
// chunks in parallel and combines the chunks in order: the same whatever the threads.

#include "morton_code.h"
#include "radix_sort.h"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace volchange::detail {

/// Points per chunk of the loops over every point.
constexpr std::size_t kPointsPerChunk = 1 << 16;

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  Eigen::Vector3f hi = -lo;
  void extend(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
};

/// The box around \p points, which must be finite: the first point with a non-finite coordinate is
/// named (\p which: "reference" or "target") in the Error thrown.
Box finiteBox(const std::vector<Eigen::Vector3f>& points, const char* which, int threads);

/// Points quantised to the depth-15 voxels of the cube, sorted by Morton code (ties in input order).
std::vector<KeyedIndex> sortedCodes(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& cube_min,
                                    double cube_size, int threads);

/// Whether the median point count of the occupied voxels of \p depth is at least \p k.
bool medianVoxelCountAtLeast(const std::vector<KeyedIndex>& sorted, int depth, std::size_t k, int threads);

/// [begin, end) of the points of node \p code at \p depth in a sorted code array.
std::pair<std::size_t, std::size_t> pointRange(const std::vector<KeyedIndex>& sorted, std::uint64_t code, int depth);

/// An occupied voxel with both dates' point counts.
struct Cell {
  std::uint64_t code;
  std::uint32_t reference, target;
};

/// Occupied voxels of \p depth with both dates' counts, in Morton order.
std::vector<Cell> mergeCells(const std::vector<KeyedIndex>& ref, const std::vector<KeyedIndex>& tgt, int depth,
                             int threads);

}  // namespace volchange::detail
