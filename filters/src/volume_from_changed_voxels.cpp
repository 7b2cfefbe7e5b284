#include <volchange/filters/volume_from_changed_voxels.h>

#include <volchange/common/error.h>

#include "cell_table.h"
#include "enclosed_cells.h"
#include "floor_to_int.h"
#include "grid_neighbours.h"
#include "nearest_in_plane.h"
#include "plane_from_moments.h"
#include "wall_crossing.h"
#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <future>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

namespace volchange {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Area samples per cell side: enough for sub-leaf weights, bounded for very coarse cells.
constexpr int kMaxSamplesPerSide = 32;

/// Vertical interval [lo, hi] of a column.
struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void extend(double a, double b) {
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  bool empty() const { return lo > hi; }
};

/// The ground lattice: cell (ix, iy) covers [x0 + ix s, x0 + (ix+1) s) x [y0 + iy s, ...).
struct Lattice {
  double x0 = 0, y0 = 0, s = 1;
  int ix(double x) const { return detail::floorToInt((x - x0) / s); }
  int iy(double y) const { return detail::floorToInt((y - y0) / s); }
};

/// The change extent of every cell a changed voxel overlaps (an open overlap: touching edges don't count).
std::map<std::pair<int, int>, Extent> changeExtents(const ChangedVoxels& voxels, const Lattice& lattice) {
  std::map<std::pair<int, int>, Extent> extents;  // ordered: deterministic iteration by (ix, iy)
  const double eps = 1e-6 * lattice.s;
  for (const auto& v : voxels) {
    const double h = 0.5 * v.size;
    const int ix0 = lattice.ix(v.center.x() - h + eps), ix1 = lattice.ix(v.center.x() + h - eps);
    const int iy0 = lattice.iy(v.center.y() - h + eps), iy1 = lattice.iy(v.center.y() + h - eps);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) extents[{iy, ix}].extend(v.center.z() - h, v.center.z() + h);
  }
  return extents;
}

/// Each cell's extent widened to those of the changed cells within \p rings cells. Where one date has a
/// hole, the detector sees no change of that date there and the cell's extent stops short of that date's
/// surface (a hole in the new roof of a removed storey leaves only the old roof's voxels): the
/// neighbours' extents restore it, so that the surface found around the hole is not clipped away.
std::map<std::pair<int, int>, Extent> dilatedExtents(const std::map<std::pair<int, int>, Extent>& extents, int rings) {
  // The square's union as a pass along the rows, then one along the columns: 2 (2r + 1) steps per cell,
  // not (2r + 1)^2 (rings are many where the cells are small).
  detail::CellTable<Extent> along_rows(2 * extents.size());
  for (const auto& [ij, e] : extents)
    for (int dx = -rings; dx <= rings; ++dx) along_rows.emplace(ij.second + dx, ij.first, Extent{}).first->extend(e.lo, e.hi);
  std::map<std::pair<int, int>, Extent> out;
  for (const auto& [ij, e] : extents) {
    Extent d;
    for (int dy = -rings; dy <= rings; ++dy)
      if (const Extent* row = along_rows.find(ij.second, ij.first + dy)) d.extend(row->lo, row->hi);
    out.emplace_hint(out.end(), ij, d);
  }
  return out;
}

/// The top up to which each cell's points are gathered: the highest top of the extents within \p reach
/// cells (any cell, changed or not), by rows then columns as above.
detail::CellTable<double> gatherTops(const std::map<std::pair<int, int>, Extent>& extents, int reach, double above) {
  const double lowest = -std::numeric_limits<double>::infinity();
  detail::CellTable<double> along_rows(2 * extents.size());
  std::vector<std::pair<int, int>> row_cells;  // (ix, iy), in the order first reached
  for (const auto& [ij, e] : extents)
    for (int dx = -reach; dx <= reach; ++dx) {
      const auto [top, fresh] = along_rows.emplace(ij.second + dx, ij.first, lowest);
      if (fresh) row_cells.emplace_back(ij.second + dx, ij.first);
      *top = std::max(*top, e.hi + above);
    }
  detail::CellTable<double> tops(2 * row_cells.size());
  for (const auto& [ix, iy] : row_cells) {
    const double row_top = *along_rows.find(ix, iy);
    for (int dy = -reach; dy <= reach; ++dy) {
      double* top = tops.emplace(ix, iy + dy, lowest).first;
      *top = std::max(*top, row_top);
    }
  }
  return tops;
}

/// Runs \p each(0) (the reference's work) and \p each(1) (the target's), which share nothing: side by side
/// (their serial parts would otherwise leave a core idle), unless one thread is asked for.
template <typename Each>
void forBothDates(int threads, const Each& each) {
  std::future<void> target;
  if (threads != 1) target = std::async(std::launch::async, [&] { each(1); });
  each(0);
  if (target.valid()) target.get();
  else each(1);
}

/// The rings of cells of size \p s that reach \p distance: the nearest whole number, at least one.
int ringsFor(double distance, double s) {
  if (!(distance > 0.0)) return 0;
  return static_cast<int>(std::clamp(std::round(distance / s), 1.0, 1e4));
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// The smallest multiple of the leaf size whose cells hold min_points points of each date inside the
/// change extent (median over the cells under the change). Walls and outliers are counted too: this
/// only sizes the grid, it does not measure heights.
double chooseGridSize(const ChangedVoxels& voxels, double leaf, const Eigen::Vector2d& lattice_origin,
                      const PointCloud& reference, const PointCloud& target, int min_points, int threads) {
  constexpr int kMaxMultiple = 64;
  const PointCloud* clouds[2] = {&reference, &target};
  // Each chunk of points counts into its own tally, summed after: the lookups run in parallel and the
  // counts are the same whatever the threads. At most kMaxTallies chunks, so the tallies stay small.
  constexpr std::size_t kMaxTallies = 32;
  const std::size_t chunk = std::max<std::size_t>(
      1 << 16, (std::max(reference.size(), target.size()) + kMaxTallies - 1) / kMaxTallies);
  std::vector<std::vector<int>> tallies(kMaxTallies);
  for (int k = 1; k <= kMaxMultiple; ++k) {
    const Lattice lattice{lattice_origin.x(), lattice_origin.y(), k * leaf};
    const auto extents = changeExtents(voxels, lattice);
    std::vector<Extent> extent;
    extent.reserve(extents.size());
    detail::CellTable<std::uint32_t> cell_of(extents.size());
    for (const auto& [ij, e] : extents) {
      cell_of.emplace(ij.second, ij.first, static_cast<std::uint32_t>(extent.size()));
      extent.push_back(e);
    }
    std::vector<int> counts[2];
    for (int d = 0; d < 2; ++d) {
      const auto& points = clouds[d]->points;
      const std::size_t chunks = (points.size() + chunk - 1) / chunk;
      parallelFor(points.size(), chunk, threads, [&](std::size_t first, std::size_t last) {
        std::vector<int>& tally = tallies[first / chunk];
        tally.assign(extent.size(), 0);
        for (std::size_t i = first; i < last; ++i) {
          const Eigen::Vector3f& p = points[i];
          const std::uint32_t* c = cell_of.find(lattice.ix(p.x()), lattice.iy(p.y()));
          if (c && p.z() >= extent[*c].lo - leaf && p.z() <= extent[*c].hi + leaf) ++tally[*c];
        }
      });
      counts[d].assign(extent.size(), 0);
      for (std::size_t t = 0; t < chunks; ++t)
        for (std::size_t c = 0; c < extent.size(); ++c) counts[d][c] += tallies[t][c];
    }
    std::vector<double> fewest(extent.size());
    for (std::size_t c = 0; c < extent.size(); ++c) fewest[c] = std::min(counts[0][c], counts[1][c]);
    if (median(fewest) >= min_points || k == kMaxMultiple) return lattice.s;
  }
  return leaf * kMaxMultiple;
}

/// One date's points around the change with what the height rule needs to know about each.
class DateSurface {
 public:
  DateSurface(const PointCloud& cloud, const Lattice& lattice, const detail::CellTable<double>& gather_top,
              const VolumeFromChangedVoxels::Options& options, double leaf)
      : cloud_(&cloud), lattice_(lattice), leaf_(leaf), options_(options) {
    gather(gather_top, nullptr);
  }

  /// Gathers the points under \p more_top too that \p gathered_top (the tops gathered up to so far) left
  /// out: the cells around the holes that the first rings did not fill, farther out.
  void gatherMore(const detail::CellTable<double>& more_top, const detail::CellTable<double>& gathered_top) {
    gather(more_top, &gathered_top);
  }

  std::size_t outliers() const { return static_cast<std::size_t>(std::count(outlier_.begin(), outlier_.end(), 1)); }

  /// Classifies the points of \p cells (ix, iy) not classified yet, and the neighbours they are judged
  /// by (see classify()). The heights read only the classes of the points in and around the cells they
  /// measure: most points gathered, there for the neighbour searches and the holes' rings, need none.
  void classifyCells(const std::vector<std::pair<int, int>>& cells) {
    std::vector<std::uint8_t> wanted(points_.size(), 0);
    for (const auto& [ix, iy] : cells)
      if (const auto* b = bucket(ix, iy))
        for (std::uint32_t j : *b) wanted[j] = !judged_[j];
    classify(ascending(wanted));
  }

  enum class Found { Surface, Hole };
  struct Height {
    Found found = Found::Hole;
    /// The clipped surface at the cell's m x m samples, row by row; NaN at a sample whose nearest
    /// surface points of this date all lie across a wall (a hole on the sample's side of it).
    std::vector<double> z;
    std::size_t top_points = 0;
    /// Over the samples seen; NaN when none is.
    double mean() const {
      double sum = 0.0;
      std::size_t n = 0;
      for (double v : z)
        if (!std::isnan(v)) sum += v, ++n;
      return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
    }
    /// The fraction of the samples seen.
    double seen() const {
      const auto n = std::count_if(z.begin(), z.end(), [](double v) { return !std::isnan(v); });
      return z.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(z.size());
    }
  };

  /// Samples per side that cell (ix, iy) needs for this date: about two per point spacing (and per
  /// leaf) along each side, so that each sample stands for much less than one point's area whatever the
  /// voxels' size.
  int samplesPerSide(int ix, int iy, double hi) const {
    std::size_t n = 0;
    if (const auto* own = bucket(ix, iy))
      for (std::uint32_t j : *own) n += surfacePoint(j) && z(j) <= hi;
    const double per_side = std::max(2.0 * std::sqrt(static_cast<double>(n)), 2.0 * lattice_.s / leaf_);
    return std::clamp(static_cast<int>(std::ceil(per_side)), 2, kMaxSamplesPerSide);
  }

  /// The date's surface in cell (ix, iy) at m x m samples, clipped to the change extent [lo, hi].
  Height measure(int ix, int iy, double lo, double hi, int m) const { return surfaceWithin(ix, iy, lo, hi, m); }

  /// This date's walls with height in [lo, hi] over the cells within \p rings of cell (ix, iy), seen
  /// from above in squares of \p step.
  detail::WallCrossing wallsAround(int ix, int iy, int rings, double lo, double hi, double step) const {
    const double s = lattice_.s;
    detail::WallCrossing walls(lattice_.x0 + (ix - rings) * s, lattice_.y0 + (iy - rings) * s, (2 * rings + 1) * s, step);
    for (int dy = -rings; dy <= rings; ++dy)
      for (int dx = -rings; dx <= rings; ++dx)
        if (const auto* b = bucket(ix + dx, iy + dy))
          for (std::uint32_t j : *b)
            if (vertical_[j] && !outlier_[j] && z(j) >= lo && z(j) <= hi) {
              const Eigen::Vector3f& p = points_[j];
              walls.addWallPoint(p.x(), p.y());
            }
    return walls;
  }

 private:
  /// Appends the cloud's points under \p top_of but not under \p before (when given) and indexes them
  /// with the points gathered before. Appended points come after all others: the buckets stay ascending.
  void gather(const detail::CellTable<double>& top_of, const detail::CellTable<double>* before) {
    const std::size_t first = points_.size();
    for (std::size_t i = 0; i < cloud_->size(); ++i) {
      const auto& p = cloud_->points[i];
      const int ix = lattice_.ix(p.x()), iy = lattice_.iy(p.y());
      const double* top = top_of.find(ix, iy);
      if (!top || p.z() > *top) continue;
      if (before)
        if (const double* gathered = before->find(ix, iy); gathered && p.z() <= *gathered) continue;
      const auto [b, fresh] = bucket_of_.emplace(ix, iy, static_cast<std::uint32_t>(buckets_.size()));
      if (fresh) buckets_.emplace_back();
      buckets_[*b].push_back(static_cast<std::uint32_t>(points_.size()));
      points_.push_back(p);
    }
    if (before && points_.size() == first) return;
    const std::size_t n = points_.size();
    grid_ = detail::GridNeighbours(points_, leaf_);
    for (auto* flags : {&outlier_, &vertical_, &off_surface_, &flagged_, &judged_}) flags->resize(n, 0);
  }

  /// Least-squares plane through the gathered points [first, last): (unit normal, centroid).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> plane(const detail::Neighbour* first, const detail::Neighbour* last) const {
    // Moments of the offsets from the first point: one pass, well conditioned.
    const Eigen::Vector3d origin = points_[first->index].cast<double>();
    detail::PointMoments moments;
    for (const auto* j = first; j != last; ++j) {
      const Eigen::Vector3d q = points_[j->index].cast<double>() - origin;
      moments.add(q.x(), q.y(), q.z());
    }
    return {detail::planeFromCovariance(moments.covariance()).normal, origin + moments.mean()};
  }

  /// Outliers (statistical test on the mean neighbour distance), wall points (normal near horizontal),
  /// and the points where a wall meets a floor or a roof: their normals tilt halfway, but they sit off the
  /// plane of their non-wall neighbours by more than half a leaf. Counting those as surface would give
  /// every footprint edge the weight of a strip of wall at the wall's foot and top, biasing edge cells.
  /// Judges the points \p judge (ascending, not judged yet) and flags (outlier, wall) their neighbours.
  /// The outlier limit comes from the first points judged: those of the measured cells and their ring,
  /// the surfaces the heights are taken from.
  void classify(const std::vector<std::uint32_t>& judge) {
    const auto& options = options_;
    if (judge.empty()) return;
    const std::size_t k = static_cast<std::size_t>(std::min<int>(options.neighbours + 1, static_cast<int>(points_.size())));
    const std::vector<detail::Neighbour> nearest = grid_.nearestOf(judge, static_cast<int>(k), options.threads);
    // The junction test reads the flags of every neighbour of a judged point.
    for (std::uint32_t j : judge) judged_[j] = 1;
    std::vector<std::uint8_t> unflagged(points_.size(), 0);
    for (const auto& q : nearest) unflagged[q.index] = !flagged_[q.index] && !judged_[q.index];
    const std::vector<std::uint32_t> flag_only = ascending(unflagged);
    const std::vector<detail::Neighbour> flag_nearest = grid_.nearestOf(flag_only, static_cast<int>(k), options.threads);
    const std::vector<double> judged_distance = flag(judge, nearest, k);
    if (std::isnan(outlier_limit_)) {
      double sum = 0.0, sum2 = 0.0;
      std::size_t finite = 0;
      for (double d : judged_distance)
        if (std::isfinite(d)) sum += d, sum2 += d * d, ++finite;
      const double mu = finite ? sum / finite : 0.0, sigma = finite ? std::sqrt(std::max(0.0, sum2 / finite - mu * mu)) : 0.0;
      outlier_limit_ = finite ? mu + options.outlier_std_ratio * sigma : -std::numeric_limits<double>::infinity();
    }
    for (std::size_t r = 0; r < judge.size(); ++r) outlier_[judge[r]] = !(judged_distance[r] <= outlier_limit_);
    const std::vector<double> flag_distance = flag(flag_only, flag_nearest, k);
    for (std::size_t r = 0; r < flag_only.size(); ++r) outlier_[flag_only[r]] = !(flag_distance[r] <= outlier_limit_);

    constexpr std::size_t kChunk = 4096;
    parallelFor(judge.size(), kChunk, options.threads, [&](std::size_t first, std::size_t last) {
      std::vector<detail::Neighbour> support;
      std::vector<double> residuals;
      for (std::size_t r = first; r < last; ++r) {
        const std::uint32_t j = judge[r];
        if (vertical_[j] || outlier_[j]) continue;
        support.clear();
        for (std::size_t a = 0; a < k; ++a) {
          const detail::Neighbour& q = nearest[r * k + a];
          if (!vertical_[q.index] && !outlier_[q.index]) support.push_back(q);
        }
        if (support.size() < 3 || support.size() == k) continue;  // no wall nearby
        const auto [normal, centroid] = plane(support.data(), support.data() + support.size());
        const Eigen::Vector3d p = points_[j].cast<double>();
        // Off the plane by more than the plane's own scatter (3 robust sigmas), and never more than half
        // a leaf: the leaf may be metres when the detector worked coarse, the noise is centimetres.
        residuals.clear();
        for (const auto& q : support)
          residuals.push_back(std::abs(normal.dot(points_[q.index].cast<double>() - centroid)));
        const double sigma = 1.4826 * median(residuals);
        off_surface_[j] = std::abs(normal.dot(p - centroid)) > std::min(0.5 * leaf_, std::max(3.0 * sigma, 1e-3));
      }
    });
    for (std::uint32_t j : judge) off_surface_[j] = off_surface_[j] || vertical_[j];
  }

  /// The positions where \p marks is set, ascending: cheaper than sorting the marks' many duplicates.
  static std::vector<std::uint32_t> ascending(const std::vector<std::uint8_t>& marks) {
    std::vector<std::uint32_t> out;
    for (std::size_t j = 0; j < marks.size(); ++j)
      if (marks[j]) out.push_back(static_cast<std::uint32_t>(j));
    return out;
  }

  /// Sets the wall flag of \p points from their \p nearest (k per point) and returns their mean
  /// neighbour distances, for the outlier test.
  std::vector<double> flag(const std::vector<std::uint32_t>& points, const std::vector<detail::Neighbour>& nearest,
                           std::size_t k) {
    std::vector<double> mean_distance(points.size(), 0.0);
    const double min_nz = std::sin(options_.vertical_surface_angle_deg * kPi / 180.0);
    // Each point's own entries only: the same whatever the threads.
    constexpr std::size_t kChunk = 4096;
    parallelFor(points.size(), kChunk, options_.threads, [&](std::size_t first, std::size_t last) {
      for (std::size_t r = first; r < last; ++r) {
        double sum = 0.0;
        const detail::Neighbour* own = &nearest[r * k];  // the point's k nearest, itself first
        for (std::size_t a = 0; a < k; ++a) sum += std::sqrt(static_cast<double>(own[a].d2));
        mean_distance[r] = k > 1 ? sum / static_cast<double>(k - 1) : std::numeric_limits<double>::infinity();
        if (k >= 3) vertical_[points[r]] = std::abs(plane(own, own + k).first.z()) < min_nz;
        flagged_[points[r]] = 1;
      }
    });
    return mean_distance;
  }

  const std::vector<std::uint32_t>* bucket(int ix, int iy) const {
    const std::uint32_t* b = bucket_of_.find(ix, iy);
    return b ? &buckets_[*b] : nullptr;
  }

  double z(std::uint32_t j) const { return points_[j].z(); }
  /// Neither an outlier nor on a wall nor where a wall meets a floor or a roof.
  bool surfacePoint(std::uint32_t j) const { return !outlier_[j] && !off_surface_[j]; }

  /// Area-weighted mean over the cell of the date's surface clipped to [lo, hi]: surface points above hi
  /// are ignored (an unchanged roof over a removed wall), and where the surface lies below lo it counts as
  /// lo (a cell half on a removed roof, half on unchanged ground, counts the roof half only). A hole
  /// when the cell holds no surface point: walls alone have no ground area, and giving the cell their top
  /// (a facade's foot seen where the ground beside it is a hole) makes a storey of a sliver.
  Height surfaceWithin(int ix, int iy, double lo, double hi, int m) const {
    Height h;
    const auto* own = bucket(ix, iy);
    if (!own) return h;
    auto usable = [&](std::uint32_t j) { return !outlier_[j] && z(j) <= hi; };
    const std::size_t surface = static_cast<std::size_t>(
        std::count_if(own->begin(), own->end(), [&](std::uint32_t j) { return usable(j) && !off_surface_[j]; }));
    if (surface == 0) return h;
    h.found = Found::Surface;
    // The cell's height is the mean of the surface over its area, each point standing for the area
    // nearest to it (samples on a lattice finer than the leaf, each taking its nearest surface point,
    // points of the neighbouring cells included). A plain mean of the points would give the points where
    // walls meet the ground and the roof the weight of extra samples and pull every edge cell to half
    // height; nearest-point areas give them only the thin strip along the wall they stand on.
    // A sample takes no point across a wall of the extent, though: where this date has a hole on the
    // sample's side (the ground at a facade's foot, a slab by a wall), the nearest point across is the
    // roof over the ground or the ground beside the slab, a full storey off. The next nearest on the
    // sample's side stands in; with none near, the sample is unseen (NaN).
    const double s = lattice_.s;
    const double x0 = lattice_.x0 + ix * s, y0 = lattice_.y0 + iy * s;
    // Squares of half the points' spacing: a wall's points, seen from above, leave no gap in its line.
    const double spacing = s / std::sqrt(static_cast<double>(surface));
    const detail::WallCrossing walls = wallsAround(ix, iy, 1, lo, hi, std::max(0.5 * spacing, s / m));
    const std::vector<std::uint32_t>* around[9] = {};  // the cell and its ring, row by row
    std::size_t candidates = 0;
    for (int a = 0; a < 9; ++a)
      if ((around[a] = bucket(ix + a % 3 - 1, iy + a / 3 - 1))) candidates += around[a]->size();
    std::vector<Eigen::Vector3d> near;
    near.reserve(candidates);
    for (const auto* b : around)
      if (b)
        for (std::uint32_t j : *b)
          if (usable(j) && !off_surface_[j]) near.push_back(points_[j].cast<double>());
    const detail::NearestInPlane nearest(near, x0 - s, y0 - s, 3.0 * s);
    h.z.resize(static_cast<std::size_t>(m) * m);
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        const double x = x0 + (a + 0.5) * s / m, y = y0 + (b + 0.5) * s / m;
        std::optional<std::size_t> q = nearest.nearest(x, y);
        // Only points within two cells stand in: a sample farther from this date's surface on its side
        // of the wall lies in a hole of it (and the search stays bounded where a wall has much on its
        // far side).
        if (walls.crosses(x, y, near[*q].x(), near[*q].y()))
          q = nearest.nearestAccepted(x, y, 4.0 * s * s, [&](std::size_t i) {
            return !walls.crosses(x, y, near[i].x(), near[i].y());
          });
        h.z[static_cast<std::size_t>(b) * m + a] =
            q ? std::max(near[*q].z(), lo) : std::numeric_limits<double>::quiet_NaN();
      }
    h.top_points = surface;
    return h;
  }

  const PointCloud* cloud_;
  Lattice lattice_;
  double leaf_;
  // The gathered points, in the cloud's order: a cell's points (ascending) lie close together, where
  // reaching them through their cloud indices missed the cache on most.
  std::vector<Eigen::Vector3f> points_;
  detail::CellTable<std::uint32_t> bucket_of_;  // cell -> its bucket
  std::vector<std::vector<std::uint32_t>> buckets_;  // the gathered points of each cell, ascending
  VolumeFromChangedVoxels::Options options_;
  detail::GridNeighbours grid_;  // over every gathered point: the candidates of every search
  double outlier_limit_ = std::numeric_limits<double>::quiet_NaN();  // set by the first points judged
  // Bytes: written from several threads. vertical_: on a wall (by the normal); off_surface_: on a wall
  // or where one meets a floor or a roof; flagged_: outlier_ and vertical_ set; judged_: off_surface_ too.
  std::vector<std::uint8_t> outlier_, vertical_, off_surface_, flagged_, judged_;
};

}  // namespace

VolumeFromChangedVoxels::Summary VolumeFromChangedVoxels::compute() {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options_.IsValid(&why)) throw Error("VolumeFromChangedVoxels: invalid options: " + why);
  if (!reference_ || !target_) throw Error("VolumeFromChangedVoxels: the reference and target clouds must be set");
  if ((reference_->shift - target_->shift).cwiseAbs().maxCoeff() > 1e-6)
    throw Error("VolumeFromChangedVoxels: the reference and target clouds have different shifts; read the target "
                "with the reference's shift");
  Summary summary;
  summary.changed_voxels = voxels_.size();
  summary.grid_size = options_.grid_size;
  if (voxels_.empty()) {
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  }
  double leaf = std::numeric_limits<double>::infinity();
  for (const auto& v : voxels_) {
    if (!(v.size > 0.0) || !v.center.allFinite())
      throw Error("VolumeFromChangedVoxels: a changed voxel has a non-positive size or a non-finite centre");
    leaf = std::min(leaf, v.size);
  }
  // The lattice passes through the lowest corner of the finest voxels (whatever their order), so cells
  // that are multiples of the leaf size follow the voxel lattice and a voxel never straddles two cells.
  Eigen::Vector2d lattice_origin = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : voxels_)
    if (v.size == leaf) lattice_origin = lattice_origin.cwiseMin(v.center.head<2>() - Eigen::Vector2d::Constant(0.5 * leaf));
  reportProgress(options_.progress, "volume: grid", 0.0);
  if (summary.grid_size <= 0.0) {
    summary.grid_size =
        chooseGridSize(voxels_, leaf, lattice_origin, *reference_, *target_, options_.min_points_per_cell,
                       options_.threads);
    summary.grid_size_automatic = true;
  }
  const Lattice lattice{lattice_origin.x(), lattice_origin.y(), summary.grid_size};
  const int rings = ringsFor(options_.hole_fill_distance, lattice.s);
  summary.hole_fill_rings = rings;
  // The footprint's holes, up to the width the rings fill from both sides, are measured with it: where one
  // date saw nothing of a surface that went, the other's changed surroundings give the change's extent.
  std::map<std::pair<int, int>, Extent> footprint = changeExtents(voxels_, lattice);
  std::vector<std::pair<int, int>> footprint_cells;
  footprint_cells.reserve(footprint.size());
  for (const auto& cell : footprint) footprint_cells.push_back(cell.first);
  for (const auto& ij : detail::enclosedCells(footprint_cells, 2 * rings)) footprint.emplace(ij, Extent{});
  const auto extents = dilatedExtents(footprint, rings);

  // Every cell a hole may take its height from is gathered, up to the top of the change extents it serves
  // and 3 leaves above it: neighbours for the normals of its top points. In two steps: around every cell
  // out to the first rings, and around the holes those leave open out to all of them. Most holes fill
  // from the first ring, and all the rings around every changed cell of a dense survey are most of it
  // (a 20M-point pair: 85% of the points gathered, against 30%).
  constexpr int kFirstRings = 3;
  const int first_rings = std::min(rings, kFirstRings);
  const double normals_margin = 3.0 * leaf;
  const detail::CellTable<double> gather_top = gatherTops(extents, first_rings + 1, normals_margin);
  // The heights read the classes of the points in the measured cells and their ring only.
  std::vector<std::pair<int, int>> measured_cells;
  for (const auto& [ij, e] : extents)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) measured_cells.emplace_back(ij.second + dx, ij.first + dy);
  std::sort(measured_cells.begin(), measured_cells.end());
  measured_cells.erase(std::unique(measured_cells.begin(), measured_cells.end()), measured_cells.end());
  reportProgress(options_.progress, "volume: surfaces", 0.1);
  // The two dates' surfaces share nothing: the target's is built beside the reference's (their serial
  // parts, gathering and sorting, would otherwise leave a core idle), unless one thread is asked for.
  const auto surfaceOf = [&](const PointCloud& cloud) {
    DateSurface surface(cloud, lattice, gather_top, options_, leaf);
    surface.classifyCells(measured_cells);
    return surface;
  };
  std::future<DateSurface> target_surface;
  if (options_.threads != 1) target_surface = std::async(std::launch::async, surfaceOf, std::cref(*target_));
  DateSurface reference = surfaceOf(*reference_);
  reportProgress(options_.progress, "volume: surfaces", 0.4);
  DateSurface target = target_surface.valid() ? target_surface.get() : surfaceOf(*target_);
  reportProgress(options_.progress, "volume: heights", 0.7);

  // Every cell is measured on its own (in parallel), then gathered in the extents' order. A date with a
  // hole in a cell takes its height from the rings around it, measured once their points are classified.
  struct Measured {
    Cell cell;
    bool left_out = false;
    int samples = 0;
    bool hole[2] = {false, false};  // the date has no height of its own here
    bool filled[2] = {false, false};  // ... and took one from a ring of cells around
    double seen[2] = {0.0, 0.0};  // the fraction of the samples the date sees
    std::size_t used[2] = {0, 0};
  };
  const std::vector<std::pair<std::pair<int, int>, Extent>> ordered(extents.begin(), extents.end());
  std::vector<Measured> measured(ordered.size());
  DateSurface* dates[2] = {&reference, &target};
  const auto heightsOf = [](Measured& m) { return std::array<double*, 2>{&m.cell.reference_height, &m.cell.target_height}; };
  constexpr std::size_t kCellsPerChunk = 16;
  parallelFor(ordered.size(), kCellsPerChunk, options_.threads, [&](std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      const auto [iy, ix] = ordered[c].first;
      const Extent& e = ordered[c].second;
      const double lo = e.lo - leaf, hi = e.hi + leaf;
      Measured& m = measured[c];
      m.cell.ix = ix;
      m.cell.iy = iy;
      m.samples = std::max(reference.samplesPerSide(ix, iy, hi), target.samplesPerSide(ix, iy, hi));
      DateSurface::Height heights[2] = {reference.measure(ix, iy, lo, hi, m.samples),
                                        target.measure(ix, iy, lo, hi, m.samples)};
      // Where one date sees its surface at a sample and the other does not (its surface there lies
      // across a wall from a hole), nothing shows a change at that sample: missing data is not change.
      if (heights[0].found == DateSurface::Found::Surface && heights[1].found == DateSurface::Found::Surface)
        for (std::size_t k = 0; k < heights[0].z.size(); ++k) {
          double& r = heights[0].z[k];
          double& t = heights[1].z[k];
          if (std::isnan(r)) r = t;
          else if (std::isnan(t)) t = r;
        }
      const auto height = heightsOf(m);
      for (int d = 0; d < 2; ++d) {
        m.seen[d] = heights[d].seen();
        const double mean =
            heights[d].found == DateSurface::Found::Surface ? heights[d].mean() : std::numeric_limits<double>::quiet_NaN();
        m.hole[d] = std::isnan(mean);
        if (!m.hole[d]) *height[d] = mean, m.used[d] = heights[d].top_points;
      }
    }
  });
  // A hole takes its height from the nearest ring of cells that has any, ring by ring: each ring's cells
  // and their own rings are classified only for the holes the rings before left unfilled (most fill
  // from the first ring).
  const double s = lattice.s;
  int classified = 1;  // the cells within this many rings of every hole (the measured cells' ring)
  for (int ring = 1; ring <= rings; ++ring) {
    if (ring == first_rings + 1) {
      const auto gatherFarther = [&](int d) {
        std::map<std::pair<int, int>, Extent> open;
        for (std::size_t c = 0; c < measured.size(); ++c)
          if (measured[c].hole[d] && !measured[c].filled[d]) open.insert(ordered[c]);
        if (!open.empty()) dates[d]->gatherMore(gatherTops(open, rings + 1, normals_margin), gather_top);
      };
      forBothDates(options_.threads, gatherFarther);
    }
    // Ring `ring` reads the classes of the cells within ring + 1 of its holes. A classification scans all
    // the date's gathered points once, however few cells it is asked for, so the squares around the open
    // holes are classified out to twice the ring (the next rings' too), from where the last stopped: a
    // reach of n rings costs log2(n) scans, not n. The classes do not depend on the order they are
    // computed in.
    if (ring + 1 > classified) {
      const int from = classified, to = std::min(rings + 1, std::max(ring + 1, 2 * ring));
      const auto classifySquares = [&](int d) {
        std::vector<std::pair<int, int>> cells;
        for (const Measured& m : measured)
          if (m.hole[d] && !m.filled[d])
            for (int dy = -to; dy <= to; ++dy) {
              const bool inner_row = std::abs(dy) <= from;  // the row's middle was classified before
              for (int dx = -to; dx <= to; dx = (inner_row && dx == -from - 1) ? from + 1 : dx + 1)
                cells.emplace_back(m.cell.ix + dx, m.cell.iy + dy);
            }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        dates[d]->classifyCells(cells);
      };
      forBothDates(options_.threads, classifySquares);
      classified = to;
    }
    parallelFor(ordered.size(), kCellsPerChunk, options_.threads, [&](std::size_t first, std::size_t last) {
      for (std::size_t c = first; c < last; ++c) {
        Measured& m = measured[c];
        const int ix = m.cell.ix, iy = m.cell.iy;
        const Extent& e = ordered[c].second;
        const double lo = e.lo - leaf, hi = e.hi + leaf;
        const double cx = lattice.x0 + (ix + 0.5) * s, cy = lattice.y0 + (iy + 0.5) * s;
        for (int d = 0; d < 2; ++d) {
          if (!m.hole[d] || m.filled[d]) continue;
          // Nor from across a wall: the ground beside a building takes no height from its roof.
          const DateSurface& date = *dates[d];
          const detail::WallCrossing walls = date.wallsAround(ix, iy, ring, lo, hi, 0.25 * s);
          double sum = 0.0;
          int n = 0;
          for (int dy = -ring; dy <= ring; ++dy)
            for (int dx = -ring; dx <= ring; ++dx) {
              if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
              if (walls.crosses(cx, cy, cx + dx * s, cy + dy * s)) continue;
              const double z = date.measure(ix + dx, iy + dy, lo, hi, m.samples).mean();
              if (!std::isnan(z)) sum += z, ++n;
            }
          if (n > 0) *heightsOf(m)[d] = sum / n, m.filled[d] = true;
        }
      }
    });
  }
  summary.outliers_rejected = reference.outliers() + target.outliers();
  for (Measured& m : measured) {
    m.left_out = (m.hole[0] && !m.filled[0]) || (m.hole[1] && !m.filled[1]);
    m.cell.reference_filled = m.filled[0];
    m.cell.target_filled = m.filled[1];
    if (m.left_out) continue;
    // A date with a hole over the whole cell has a height from its neighbours but none per sample: at
    // the samples the other date does not see either, nothing shows a change (a cell mostly under a
    // roof above the extent, with a hole in the ground beside the building in one date).
    const auto height = heightsOf(m);
    for (int d = 0; d < 2; ++d)
      if (m.filled[1 - d] && !m.filled[d]) *height[d] = m.seen[d] * *height[d] + (1.0 - m.seen[d]) * *height[1 - d];
  }
  int min_ix = std::numeric_limits<int>::max(), min_iy = min_ix, max_ix = std::numeric_limits<int>::min(),
      max_iy = max_ix;
  for (Measured& m : measured) {
    summary.reference_points_used += m.used[0];
    summary.target_points_used += m.used[1];
    if (m.left_out) {
      ++summary.cells_left_out;
      continue;
    }
    Cell& cell = m.cell;
    cell.height_change = cell.target_height - cell.reference_height;
    summary.cells_filled += (cell.reference_filled || cell.target_filled) ? 1 : 0;
    summary.cells.push_back(cell);
    min_ix = std::min(min_ix, cell.ix), max_ix = std::max(max_ix, cell.ix);
    min_iy = std::min(min_iy, cell.iy), max_iy = std::max(max_iy, cell.iy);
  }

  const double area = summary.grid_size * summary.grid_size;
  for (auto& c : summary.cells) {
    if (c.height_change < 0)
      summary.removed_m3 -= area * c.height_change;
    else
      summary.added_m3 += area * c.height_change;
  }
  if (!summary.cells.empty()) {
    for (auto& c : summary.cells) c.ix -= min_ix, c.iy -= min_iy;
    summary.origin = lattice_origin + summary.grid_size * Eigen::Vector2d(min_ix, min_iy);
    summary.nx = max_ix - min_ix + 1;
    summary.ny = max_iy - min_iy + 1;
  }
  reportProgress(options_.progress, "volume: heights", 1.0);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volchange
