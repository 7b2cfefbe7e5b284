#pragma once
// One survey date's points around the change, gathered column by column of the volume step's ground
// lattice: the classes the height rule reads (outlier, wall, where a wall meets a floor or a roof), the
// walls that split a cell, and a cell's area-weighted surface height.

#include "cell_table.h"
#include "grid_neighbours.h"
#include "ground_lattice.h"
#include "wall_crossing.h"

#include <volchange/common/point_cloud.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace volchange::detail {

/// One date's points around the change with what the height rule needs to know about each.
class DateSurface {
 public:
  DateSurface(const PointCloud& cloud, const GroundLattice& lattice, const CellTable<double>& gather_top,
              const VolumeFromChangedVoxels::Options& options, double leaf)
      : cloud_(&cloud), lattice_(lattice), leaf_(leaf), options_(options) {
    gather(gather_top, nullptr);
  }
  // The buckets point into bucket_points_: a move keeps them valid, a copy would not.
  DateSurface(const DateSurface&) = delete;
  DateSurface& operator=(const DateSurface&) = delete;
  DateSurface(DateSurface&&) = default;
  DateSurface& operator=(DateSurface&&) = default;

  /// Gathers the points under \p more_top too that \p gathered_top (the tops gathered up to so far) left
  /// out: the cells around the holes that the first rings did not fill, farther out.
  void gatherMore(const CellTable<double>& more_top, const CellTable<double>& gathered_top) {
    gather(more_top, &gathered_top);
  }

  std::size_t outliers() const { return static_cast<std::size_t>(std::count(outlier_.begin(), outlier_.end(), 1)); }

  /// Classifies the points of \p cells (ix, iy) not classified yet, and the neighbours they are judged
  /// by (see classify()). The heights read only the classes of the points in and around the cells they
  /// measure: most points gathered, there for the neighbour searches and the holes' rings, need none.
  void classifyCells(const std::vector<std::pair<int, int>>& cells);

  enum class Found { Surface, Hole };
  struct Height {
    Found found = Found::Hole;
    /// The clipped surface at the cell's m x m samples, row by row; NaN at a sample the date did not
    /// see: its nearest surface points all lie across a wall (a hole on the sample's side of it), or
    /// the nearest lies farther than two of the date's spacings (setSpacingFrom): inside a hole, the
    /// nearest point is the far side of it, a roof's edge for the ground at a wall's foot.
    std::vector<double> z;
    /// Where the date holds a second surface under the top one within the extent (a canopy over ground
    /// it saw): the lower surface at the samples (z where there is none); empty in a one-surface cell.
    std::vector<double> z_lower;
    /// At the samples the date did not see (the nearest surface point farther than two of its spacings,
    /// setSpacingFrom: inside a hole, the nearest is the hole's far side), the lowest and highest
    /// clipped surface on the hole's rim around the sample (the points within the nearest's distance
    /// plus two spacings): its height could be any of them. NaN at the samples seen; empty when all are.
    std::vector<double> rim_lo, rim_hi;
    std::size_t top_points = 0;
    /// How much lower the cell's mean would be on the lower surface (<= 0; 0 in a one-surface cell).
    double lowerBy() const {
      if (z_lower.empty()) return 0.0;
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t k = 0; k < z.size(); ++k)
        if (!std::isnan(z[k])) sum += z_lower[k] - z[k], ++n;
      return n ? sum / static_cast<double>(n) : 0.0;
    }
    /// Over the samples seen; NaN when none is.
    double mean() const {
      double sum = 0.0;
      std::size_t n = 0;
      for (double v : z)
        if (!std::isnan(v)) sum += v, ++n;
      return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
    }
    /// Of the samples seen, about their mean (0 with fewer than two): the surface's spread over the cell.
    double variance() const {
      const double mu = mean();
      double sum2 = 0.0;
      std::size_t n = 0;
      for (double v : z)
        if (!std::isnan(v)) sum2 += (v - mu) * (v - mu), ++n;
      return n > 1 ? sum2 / static_cast<double>(n - 1) : 0.0;
    }
    /// The fraction of the samples seen.
    double seen() const {
      const auto n = std::count_if(z.begin(), z.end(), [](double v) { return !std::isnan(v); });
      return z.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(z.size());
    }
  };

  /// Sets the date's point spacing on its top surfaces from \p cells (ix, iy, classified): the cell size
  /// over the root of the median number of surface points among the cells that hold any. A median,
  /// because the cells along edges and holes hold fewer: it is the surfaces' own density. measure()
  /// counts a sample farther than two spacings from the date's nearest surface point as unseen
  /// (Height::rim_lo, rim_hi).
  void setSpacingFrom(const std::vector<std::pair<int, int>>& cells);
  double spacing() const { return spacing_; }

  /// Samples per side that cell (ix, iy) needs for this date: about two per point spacing (and per
  /// leaf) along each side, so that each sample stands for much less than one point's area whatever the
  /// voxels' size.
  int samplesPerSide(int ix, int iy, double hi) const;

  /// The date's surface in cell (ix, iy) at m x m samples, clipped to the change extent [lo, hi].
  Height measure(int ix, int iy, double lo, double hi, int m) const { return surfaceWithin(ix, iy, lo, hi, m); }

  /// This date's walls with height in [lo, hi] over the cells within \p rings of cell (ix, iy), seen
  /// from above in squares of \p step.
  WallCrossing wallsAround(int ix, int iy, int rings, double lo, double hi, double step) const;

 private:
  /// Appends the cloud's points under \p top_of but not under \p before (when given) and indexes them
  /// with the points gathered before. Appended points come after all others: the buckets stay ascending.
  void gather(const CellTable<double>& top_of, const CellTable<double>* before);

  /// Least-squares plane through the gathered points [first, last): (unit normal, centroid).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> plane(const Neighbour* first, const Neighbour* last) const;

  /// Outliers (statistical test on the mean neighbour distance), wall points (normal near horizontal),
  /// and the points where a wall meets a floor or a roof: their normals tilt halfway, but they sit off the
  /// plane of their non-wall neighbours by more than half a leaf. Counting those as surface would give
  /// every footprint edge the weight of a strip of wall at the wall's foot and top, biasing edge cells.
  /// Judges the points \p judge (ascending, not judged yet) and flags (outlier, wall) their neighbours.
  /// The outlier limit comes from the first points judged: those of the measured cells and their ring,
  /// the surfaces the heights are taken from.
  void classify(const std::vector<std::uint32_t>& judge);

  /// The positions where \p marks is set, ascending: cheaper than sorting the marks' many duplicates.
  static std::vector<std::uint32_t> ascending(const std::vector<std::uint8_t>& marks);

  /// Sets the wall flag of \p points from their \p nearest (k per point) and returns their mean
  /// neighbour distances, for the outlier test.
  std::vector<double> flag(const std::vector<std::uint32_t>& points, const std::vector<Neighbour>& nearest,
                           std::size_t k);

  /// A cell's gathered points, ascending: a range of bucket_points_.
  struct Bucket {
    const std::uint32_t* first = nullptr;
    const std::uint32_t* last = nullptr;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
    std::size_t size() const { return static_cast<std::size_t>(last - first); }
  };

  const Bucket* bucket(int ix, int iy) const {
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
  Height surfaceWithin(int ix, int iy, double lo, double hi, int m) const;

  const PointCloud* cloud_;
  GroundLattice lattice_;
  double leaf_;
  // The gathered points, in the cloud's order: a cell's points (ascending) lie close together, where
  // reaching them through their cloud indices missed the cache on most.
  std::vector<Eigen::Vector3f> points_;
  CellTable<std::uint32_t> bucket_of_;  // cell -> its bucket
  // Every cell's gathered points in one array, cell after cell: a vector per cell grew by push_back,
  // a reallocation at every doubling of every cell, and the two dates' threads took turns at malloc.
  std::vector<std::uint32_t> bucket_points_;
  std::vector<Bucket> buckets_;  // ranges of bucket_points_, by bucket
  VolumeFromChangedVoxels::Options options_;
  GridNeighbours grid_;  // over every gathered point: the candidates of every search
  double outlier_limit_ = std::numeric_limits<double>::quiet_NaN();
  double spacing_ = 0.0;  // setSpacingFrom; 0: every sample with a nearest point counts as seen  // set by the first points judged
  // Bytes: written from several threads. vertical_: on a wall (by the normal); off_surface_: on a wall
  // or where one meets a floor or a roof; flagged_: outlier_ and vertical_ set; judged_: off_surface_ too.
  std::vector<std::uint8_t> outlier_, vertical_, off_surface_, flagged_, judged_;
};


}  // namespace volchange::detail
