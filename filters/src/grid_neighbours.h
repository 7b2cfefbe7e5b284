#pragma once
// Exact k nearest neighbours of every point of a set, on a uniform grid of cubic cells. The volume
// step needs the neighbours of every point around the change; PCL's KdTreeFLANN opens an OpenMP team
// for every single query (FLANN's knnSearch), which on two cores cost more than the searches and
// ignored --threads. Survey points lie on surfaces, where a point's neighbours are in the cells around
// its own, and the points of one cell share those cells: they are looked up once per cell.

#include "flat_key_table.h"

#include <Eigen/Core>

#include <cstdint>
#include <utility>
#include <vector>

namespace volchange::detail {

struct KeyedIndex;

struct Neighbour {
  float d2 = 0.0f;  ///< squared distance, in float in FLANN's L2_Simple order (results match KdTreeFLANN)
  std::uint32_t index = 0;
  bool operator<(const Neighbour& o) const { return d2 < o.d2 || (d2 == o.d2 && index < o.index); }
};

class GridNeighbours {
 public:
  /// \p cell_hint: a length of the data's scale (the voxel size): the
  /// cell is derived from it and from the points' density so that an occupied cell holds a few points.
  GridNeighbours(const std::vector<Eigen::Vector3f>& points, double cell_hint);
  /// The grid of \p points, whose first points are those \p before was built on, in \p before's cells
  /// when the others lie inside them: the old points' order is merged, not sorted again (a survey's
  /// points gathered farther out around its holes). Otherwise as GridNeighbours(points, cell_hint).
  /// The neighbours found are the same either way.
  GridNeighbours(const GridNeighbours& before, const std::vector<Eigen::Vector3f>& points, double cell_hint);
  GridNeighbours() = default;  ///< no point

  /// For each point queries[r] (positions in the points, each at most once), its min(k, size) nearest
  /// points (itself included), nearest first, ties by index: entries [r * k', (r + 1) * k') with
  /// k' = min(k, size). All the points stay candidates, whichever are queried. The same whatever \p threads.
  std::vector<Neighbour> nearestOf(const std::vector<std::uint32_t>& queries, int k, int threads) const;

 private:
  using Key = std::uint64_t;
  Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const;
  /// Key bits per axis for cells 0..cells (up to kAxisBits): as few as the extent needs, so that the
  /// radix sorts of the keys make half the passes of the full width.
  void setAxisBits(double cells);
  Key keyOf(const Eigen::Vector3i& c) const;
  /// Fills the cells from \p records, the points' (cell key, index) sorted by key, indices ascending in a cell.
  void index(const std::vector<KeyedIndex>& records, const std::vector<Eigen::Vector3f>& points);
  Eigen::Vector3i cellOfKey(Key key) const;
  /// The points of cell \p c as a range of sorted_, or an empty range.
  std::pair<std::uint32_t, std::uint32_t> range(const Eigen::Vector3i& c) const;
  /// Keeps in \p best (sorted, at most k) the nearest of \p query among sorted_[begin, end).
  void offer(const Eigen::Vector3f& query, std::uint32_t begin, std::uint32_t end, int k,
             std::vector<Neighbour>& best) const;
  /// True when no point outside the cells within Chebyshev distance \p r of \p c can beat \p best.
  bool complete(const Eigen::Vector3f& query, const Eigen::Vector3i& c, int r, int k,
                const std::vector<Neighbour>& best) const;
  /// Searches the rings from \p first_ring on until complete().
  void searchFrom(const Eigen::Vector3f& query, const Eigen::Vector3i& c, int first_ring, int k,
                  std::vector<Neighbour>& best) const;

  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  Eigen::Vector3i extent_ = Eigen::Vector3i::Zero();  ///< cells per axis
  int axis_bits_ = 1;                                  ///< key bits per axis
  std::vector<std::uint32_t> sorted_;                 ///< point indices grouped by cell
  std::vector<Eigen::Vector3f> sorted_points_;        ///< the points in that order (scanned contiguously)
  std::vector<Key> keys_;                             ///< the occupied cells, sorted
  std::vector<std::uint32_t> starts_;                 ///< first position in sorted_ of each key, + end
  /// The occupied cells' ranges in sorted_, hashed: one memory access per lookup, which is what the
  /// searches wait for on large clouds. No cell key has every bit set (at most kAxisBits per axis, < 64 / 3).
  FlatKeyTable<std::pair<std::uint32_t, std::uint32_t>, ~std::uint64_t{0}, MurmurSlot> table_;
};

}  // namespace volchange::detail
