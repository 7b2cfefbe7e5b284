#pragma once
// One date's points grouped by the vertical columns of the finest voxels and sorted by height in each:
// the neighbour search and the free-space queries of the point-level step.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace volchange::detail {

class PointColumns {
 public:
  /// \p origin: the cube's minimum corner; \p cell: the finest voxel edge; \p cells: voxels per axis.
  PointColumns(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin, float cell,
               std::int32_t cells);

  std::int32_t cellOf(float coordinate, int axis) const {
    // Clamped first, then truncated: the floor of the clamped value, without a call to floorf (no
    // SSE4.1 in the baseline), which cost 5% of a run.
    const float c = (coordinate - origin_[axis]) * inverse_cell_;
    return static_cast<std::int32_t>(std::clamp(c, 0.0f, static_cast<float>(cells_ - 1)));
  }

  /// The height of the highest point (minus infinity when there is none): nothing lies over it.
  float highest() const { return highest_; }
  /// Whether some point lies within \p radius of \p p.
  bool hasPointWithin(const Eigen::Vector3f& p, float radius) const;
  /// Whether some point lies within \p radius of one of the steps start + direction * (spacing * i), i
  /// = 1..steps: hasPointWithin of each step in one pass over the columns the walk reaches, each column
  /// searched once (the steps' spheres overlap), nearest the start first. \p direction must not be zero.
  bool hasPointNearSteps(const Eigen::Vector3f& start, const Eigen::Vector3f& direction, float spacing, int steps,
                         float radius) const;
  /// Distance to the nearest point if it is closer than \p max_distance, else max_distance.
  float nearestDistance(const Eigen::Vector3f& p, float max_distance) const { return nearestPoint(p, max_distance).distance; }
  struct Nearest {
    bool found = false;  ///< a point closer than max_distance
    Eigen::Vector3f point = Eigen::Vector3f::Zero();
    float distance = 0.0f;  ///< max_distance when none
  };
  Nearest nearestPoint(const Eigen::Vector3f& p, float max_distance) const;
  /// The points within \p radius of \p p as a surface: their count, whether they are a plane (the
  /// spread across their best-fitting plane is small against the spread along it: not an edge, a corner
  /// or scattered vegetation) and p's signed distance to that plane.
  struct LocalSurface {
    std::size_t points = 0;
    bool planar = false;
    float distance = 0.0f;
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();  ///< unit, of the best-fitting plane
    Eigen::Vector3f spread = Eigen::Vector3f::Zero();  ///< eigenvalues of the points' covariance, ascending, m^2
    /// Spread in all three directions: no surface, edge or corner of one, but clutter (see kScatter).
    bool scattered() const { return points >= kMinPlanePoints && spread(0) > kScatter * spread(2); }
  };
  LocalSurface surfaceNear(const Eigen::Vector3f& p, float radius) const;
  /// The points in the vertical cylinder of \p radius about p with height in [z_low, z_high], as a surface.
  LocalSurface surfaceInCylinder(const Eigen::Vector3f& p, float radius, float z_low, float z_high) const;
  /// The same over the shell between \p inner and \p radius: p's surrounding surface without what lies
  /// right by p (a cluster p belongs to).
  LocalSurface surfaceAround(const Eigen::Vector3f& p, float inner, float radius) const;
  /// surfaceAround's plane fitted again on the points within \p band of it: the surface a few points
  /// standing off it (a cluster of outliers over the ground, beside p) would tilt or make no plane.
  /// LocalSurface::points counts the points kept.
  LocalSurface surfaceAroundTrimmed(const Eigen::Vector3f& p, float inner, float radius, float band) const;
  /// The first surface over p: the points in the vertical cylinder of \p radius about p, from the lowest
  /// one higher than p + radius up to 2 radii over it (a roof over p, or a wall going up from p).
  LocalSurface firstSurfaceAbove(const Eigen::Vector3f& p, float radius) const;
  /// The first surface under p: the points in the vertical cylinder of \p radius about p, from the
  /// highest one lower than p - radius down to 2 radii under it (the ground under a car's roof).
  LocalSurface firstSurfaceBelow(const Eigen::Vector3f& p, float radius) const;
  /// The height of the highest point lower than \p z in the vertical cylinder of \p radius about p
  /// (minus infinity when there is none).
  float highestBelow(const Eigen::Vector3f& p, float radius, float z) const;
  /// The height of the lowest point higher than \p z in the vertical cylinder of \p radius about p
  /// (infinity when there is none).
  float lowestAbove(const Eigen::Vector3f& p, float radius, float z) const;
  /// Fewer points than this make no plane.
  static constexpr std::size_t kMinPlanePoints = 5;
  /// Largest ratio of the smallest to the middle eigenvalue of the points' covariance for a plane: a
  /// noisy surface gives (noise / radius)^2, a few hundredths; an edge or a crown gives tenths.
  static constexpr double kPlanarity = 0.05;
  /// Smallest ratio of the smallest to the largest eigenvalue for scattered points: a noisy plane gives a
  /// few thousandths, the two faces of an edge a few hundredths; a tree crown or an outlier cluster,
  /// filling a volume, gives 0.2 to 0.5 (1/3 for points spread evenly in a ball). The three faces of a
  /// corner can reach it too: callers take scattered points for clutter only with more evidence.
  static constexpr float kScatter = 0.15f;
  /// How many points of column (cx, cy) lie above, within and below the height band [z - band, z + band].
  struct HeightCounts {
    std::size_t above = 0, level = 0, below = 0;
    std::size_t total() const { return above + level + below; }
    HeightCounts& operator+=(const HeightCounts& o) {
      above += o.above, level += o.level, below += o.below;
      return *this;
    }
  };
  HeightCounts countByHeight(std::int32_t cx, std::int32_t cy, float z, float band) const;
  /// Whether one of the columns (cx + dx i, cy + dy i), i = 1..columns (dx, dy in -1, 0, 1), holds a
  /// point with height in [z_low, z_high].
  bool anyInHeightRangeAlong(std::int32_t cx, std::int32_t cy, int dx, int dy, int columns, float z_low,
                             float z_high) const;

 private:
  /// The points of the columns within \p radius of p with height in [z_low, z_high], within \p radius of
  /// p in 3-D (\p sphere) or horizontally; with \p inner > 0 (sphere only), not within \p inner of p.
  /// With \p trim > 0 (sphere only), fitted a second time on the points within \p trim of the first plane.
  LocalSurface fitSurface(const Eigen::Vector3f& p, float radius, float z_low, float z_high, bool sphere,
                          float inner = 0.0f, float trim = 0.0f) const;
  /// The [begin, end) range of column (cx, cy) in points_, empty when the column holds no point.
  std::pair<std::size_t, std::size_t> column(std::int32_t cx, std::int32_t cy) const;
  /// The bit of column (cx, cy) of the occupied rectangle in occupied_, and how many columns before it
  /// hold points (its place in column_begin_ when it holds some).
  std::size_t bitOf(std::int32_t cx, std::int32_t cy) const;
  std::size_t occupiedBefore(std::size_t bit) const;
  /// Calls visit(begin, end) for each occupied column that may hold points within \p radius of p in x, y,
  /// row by row and along y in each, until visit returns false. The columns of the square of
  /// ceil(radius / cell) columns around p's that lie farther (most corners, and a side row when p is
  /// not near it) are skipped: they would hold no point that counts, and cost a search each.
  template <typename Visit>
  void forColumnsAround(const Eigen::Vector3f& p, float radius, Visit&& visit) const;
  /// The distance of \p v to the extent of column \p c along \p axis (0 inside it).
  double gapAlong(float v, std::int32_t c, int axis) const;
  /// Calls visit(begin, end) for each occupied column (x, y) with y in [y_low, y_high], along y.
  template <typename Visit>
  bool forColumnsOfRow(std::int32_t x, std::int32_t y_low, std::int32_t y_high, Visit&& visit) const;

  Eigen::Vector3f origin_;
  float inverse_cell_;
  std::int32_t cells_;
  double cell_;    // the column edge
  double margin_;  // added to a search radius before a column is skipped
  // Which columns of the occupied rectangle [x0_, x0_ + width_) x [y0_, y0_ + height_) hold points, one
  // bit each, row by row, with the count of occupied columns before each word: a column's place in
  // column_begin_ in a few instructions, where a binary search over the occupied columns (the
  // previous layout) cost most of every neighbour query. At most 0.19 bytes a column of the rectangle.
  std::int32_t x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;
  std::vector<std::uint64_t> occupied_;
  std::vector<std::uint32_t> occupied_before_;
  std::vector<std::uint32_t> column_begin_;  // occupied columns + 1 offsets into points_, row by row
  std::vector<Eigen::Vector3f> points_;      // by column, then by height
  float highest_ = -std::numeric_limits<float>::infinity();
};

}  // namespace volchange::detail
