#pragma once
/// \file
/// Stage 3 of the method: removed and added volume from the finest changed voxels, V = sum s^2 * h_i
/// over the ground cells of size s that the changed voxels project onto.
///
/// \code
///   volchange::VolumeFromChangedVoxels volume;
///   volume.setReferenceCloud(before);          // both clouds share one shift
///   volume.setTargetCloud(after);
///   volume.setChangedVoxels(finest_changed);   // from HierarchicalOctreeComparator
///   volchange::VolumeFromChangedVoxels::Summary s = volume.compute();
///   std::cout << s.BriefReport() << "\n";      // removed / added m^3
///   volchange::writeHeightChangeGeoTiff("dh.tif", s, before.shift);
/// \endcode
///
/// How a cell's height is measured (the rule, and why):
/// - The column of a cell counts only within the change extent: from the lowest bottom to the highest
///   top of the changed voxels over the cell and over the cells within Options::hole_fill_distance of it,
///   plus one voxel. Each date's surface is clipped to that extent: surfaces above it are ignored, so a
///   change that is not the top surface (a wall removed under a roof that stays) is measured, and where
///   a date's surface lies below the extent it counts as the extent's bottom, so an unchanged surface
///   never adds volume. The extent is widened over the neighbouring cells because where one date has a
///   hole the detector flags nothing of that date, and the extent would stop short of its surface.
/// - Each date's surface in the cell is the area-weighted mean of the clipped surface: the cell is
///   sampled on a lattice finer than the voxels, each sample taking the height of the nearest surface
///   point (of the cell or its neighbours). Surface points are those not isolated (statistical outlier
///   test on the k-nearest-neighbour distance), not on a vertical surface (walls have no ground area),
///   and not where a wall meets a floor or roof (off the plane of their non-wall neighbours). A cell
///   half covered by a removed roof thus counts half its height: the footprint edges sum right, where a
///   maximum, a high percentile or a plain mean of the points would pull edge cells to full or half.
/// - No sample takes its height across a wall of its date (the date's wall points in the extent, seen
///   from above): where a date has a hole on one side of a wall (the ground at a facade's foot, the
///   slab by a removed storey's wall), the nearest point across is a storey off. The nearest on the
///   sample's side within two cells stands in; with none, the sample takes the other date's height
///   there: nothing shows a change at a place one date did not see. A sample on a wall's line (in a
///   square that holds wall points) belongs to either side, and so do the points on the line with it
///   (the wall's foot and top rows): it takes the nearest point off the line, which puts a footprint
///   edge halfway between the last points seen either side of the wall whatever the grid's phase
///   (taking the foot or the top row moved the edge to a side of that square: -3.1 to +3.1% on a box).
/// - The volumes sum the cell's blocks, not the cell: squares of its samples holding about
///   Options::min_points_per_cell points of the sparser date each, V_removed = s^2 sum over the blocks of
///   w_b max(0, -dh_b) (w_b the block's share of the cell) and V_added likewise. The cell is a multiple of
///   the voxels' leaf, so at a coarse leaf it holds many more points than a height needs, and one height
///   per cell nets a removal against an addition beside it (a car gone from one bay, another parked in
///   the next: 8% of both volumes on a yard at a 1.9 m leaf). Cell::height_change stays the cell's net.
/// - A date with no surface point at all in the cell is a hole: its height is the mean of its heights
///   in the nearest ring of cells that has any (up to Options::hole_fill_distance away, clipped to this
///   cell's extent, not across a wall of that date, nor from a ring cell most of whose seen samples lie
///   across a wall within it: a cell the facade's line crosses shows the roof behind, not what is in
///   front), and only from a rim: ring cells with heights more than a right angle apart round the hole
///   (from one side only, a fill extrapolates: a cluster of outliers in front of a facade took a
///   balcony's place 7.9 m up; the next ring may close the rim), or the cell is left out and counted in
///   Summary::cells_left_out. A hole is never a drop to zero.
/// - Where a date holds two surfaces over one place within the extent (a canopy, a balcony or an
///   overhang over ground that date also saw), its surface is the top one: a point surrounded in plane
///   by points a leaf higher (filters/src/covered_points.h) is set apart, and the samples take the
///   nearest of the others. The nearest in plane of both layers made such a column's height follow
///   the points' order (0 to 48 m3 on one canopy). Whether the space between was solid the data cannot
///   say: the interval reaches the volume measured from either date's lower surface
///   (VolumeInterval::two_surface_below_m3, two_surface_above_m3), and Summary::warnings names the cells.
/// - A sample's lower surface is the lower date's only where that date saw the place: where it holds
///   points all around the cell (in each of the 8 directions along the rows, columns and diagonals,
///   within Options::hole_fill_distance) at a level above its surface there, that surface was seen
///   through a hole in one at the rim's level (an occlusion hole in a roof, the building's underside
///   seen from below through it: the facade family's no-change control put 13 m3 there over 114 m2,
///   the detector flagging both surfaces where the dates' densities differ). The sample takes the
///   rim's level, the highest within the extent (two leaves of tolerance: the levels are a leaf
///   thick): at the other date's surface nothing changed; below it the change reaches down to the rim
///   (a storey added over a hole in the old roof adds the storey, not two); above it, the other way.
///   A hole wider than twice the distance, or open on one side, stays a change: the data cannot tell it
///   from a removal, as the detector cannot (HierarchicalOctreeComparator::Options::max_hole_size).
/// - Walls have no ground area: a cell whose date holds only wall points in the extent is a hole of that
///   date (its top would make a storey of the sliver a facade's foot covers). A 2.5D grid counts thin
///   walls and parapets by the cells their top surface covers: that is the limit of any projection to a
///   ground grid.
///
/// The 95% interval of each volume (Summary::removed_interval, added_interval; volume_interval.h), the
/// level-of-detection practice of DEM-of-difference work (Lane et al. 2003, Wheaton et al. 2010) with its
/// spatially correlated part:
/// - Each date's cell height has an independent error: the spread of the surface over the cell (the
///   variance of its area samples, never below the date's noise squared: the point noise the detector
///   measured, or else the median of that variance over the date's cells of 3 points or more;
///   Summary::reference_noise_m / target_noise_m) over the number of the cell's surface points. A flat
///   cell gives noise^2 / n, independent from cell to cell. A cell across a footprint edge spreads beyond
///   the noise: its edge lies anywhere between the last points either side (uniform over a spacing,
///   (spread - noise^2)^(1/2) / sqrt(3 n) of height over the cell), placed by rules that place every edge
///   alike, so that part is summed whole over the cells (VolumeInterval::edge_sigma_m3), the largest
///   term of small objects' volumes. A hole filled from its ring takes the
///   spread of the ring's surface about the filled height, plus the noise, undivided: its height is a
///   guess from its neighbours. sigma_dh = sqrt(sigma_reference^2 + sigma_target^2), per cell
///   (Cell::height_change_sigma), and the cell's level of detection LoD = 1.96 sigma_dh.
/// - A systematic part common to every cell: the registration's vertical offset between the dates,
///   sigma_reg (Summary::registration_sigma_m), the largest of Options::registration_residual / sqrt(3)
///   (its vertical share, the residual taken as isotropic) and the pair's own estimate
///   (setMeasuredErrors; comparePair gives the detector's: the stable surfaces' spread about
///   each other's planes beyond their own noise). It moves every cell's height change alike, so its
///   volume error is sigma_reg times the area of the cells counted (removed or added), not sqrt(cells)
///   times less: a pure sum of independent cells gives intervals far too narrow.
/// - The interval: [max(0, V_lod - 1.96 sigma_V), V + 1.96 sigma_V], sigma_V^2 the cells' independent
///   parts in quadrature plus the systematic part squared, V_lod the volume of the cells whose |dh|
///   exceeds their LoD (the thresholded DoD volume; per block, a block of share w having sigma_dh / sqrt(w))
///   less the volume blocks of no change put there by chance (every block's w s^2 sigma_dh / sqrt(w) phi(1.96)). The lower end starts from V_lod because a volume sums
///   the positive parts of the changes: over cells that did not change, their noise adds up to a volume
///   > 0 that the interval must not exclude 0 from.
/// - The estimates count the change that is detected: a cell beyond its level of detection, and the
///   cells that changed the same way joined to it (8-connected: a change's edge cells, which it covers
///   in part, lie within their noise). A change within the noise of cells none of which is beyond it may
///   be none at all (the positive parts of the noise on a no-change control's flagged cells: 1.7 m3
///   per 1,000 m2 surveyed on the airborne control, 0.05 so): the interval's upper end holds it
///   (VolumeInterval::undetected_m3), the estimate does not, and the cells keep their heights.
/// - Where a date saw nothing (VolumeInterval::unseen_below_m3, unseen_above_m3): a sample farther than
///   two of the date's spacings from its nearest surface point (the spacing: the cell size over the
///   root of the median surface points per cell) takes that point's height, the far side of a hole,
///   but could have any height on the hole's rim (the points within the nearest's distance plus two
///   spacings); a hole filled from its ring could have any of its ring cells' heights. The volumes
///   could be as much more or less, summed whole like the two-surface parts: a hole over a car's edge
///   has the roof on one side of its rim and the ground on the other, and the data cannot say where the
///   edge ran (on the yard family, from the true changed voxels, this is what put the analytic volume
///   outside the interval: 18 of 24 intervals held it on seeds 4-6, 24 of 24 with this part).
/// Not included: the detector's errors (change it missed, or flagged where nothing changed: the
/// interval holds the volume of the cells it was given), cells left out (Summary::cells_left_out: their
/// volume is in neither the estimate nor the interval), horizontal misregistration (the heights are
/// clipped to the change extent, so a shifted surface that stays moves no volume but at its edges'
/// few cells, which their spread covers), and the limits of a 2.5D grid (volume under overhangs and
/// balconies the other date did not see under, openings bricked up in a wall, objects that cover few
/// cells: biases, not noise). The
/// series' cumulative interval adds the pairs' systematic parts linearly (VolumeInterval::sum).
/// bench/volume/volume_calibration measures how often the intervals hold the analytic volumes.

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/filters/changed_voxel.h>
#include <volchange/filters/volume_interval.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace volchange {

class VolumeFromChangedVoxels {
 public:
  struct Options {
    /// Ground cell size s in m; 0 = chosen from the data: the smallest multiple of the voxels' leaf size
    /// (so that cells follow the voxel lattice) whose cells hold at least min_points_per_cell points of
    /// each date (median over the cells under the change). Smaller cells follow edges more closely but
    /// have noisier heights and more holes.
    double grid_size = 0.0;
    /// Points of each date a cell should hold when grid_size is chosen automatically. 10 points give a
    /// mean height with a third of the single-point noise; more costs resolution at footprint edges.
    int min_points_per_cell = 10;
    /// How far (m) a hole takes its height from, and over which change extents are widened: the rings of
    /// cells within this distance (the nearest whole number of cells, at least one). A distance, not a
    /// count of cells, because cells shrink with the density while occlusions keep their size: the
    /// holes of a 20M-point survey are as wide as those of a 500k one. 0 leaves every hole out
    /// (underestimates); larger values bridge wider occlusions with heights from farther away. 2 m fills
    /// holes up to 4 m wide from both sides, the widest the detector treats as missing data
    /// (HierarchicalOctreeComparator::Options::max_hole_size).
    double hole_fill_distance = 2.0;
    /// Points whose surface normal is within this angle (degrees) of horizontal are on vertical surfaces
    /// and do not define a top surface. Larger values also drop steep slopes (a heap's flank at 35 deg is
    /// kept by the default); smaller ones let noisy wall points raise the cells along a wall.
    double vertical_surface_angle_deg = 20.0;
    /// Neighbours for the normals and the outlier test. More neighbours smooth normals across edges.
    int neighbours = 12;
    /// A point whose mean distance to its neighbours exceeds the mean by this many standard deviations
    /// is an outlier (mean and deviation over its date's points in the cells under the change and their
    /// ring: the surfaces the heights come from). Smaller values also eat sparse but genuine surface points.
    double outlier_std_ratio = 3.0;
    /// Worker threads for the neighbour searches, 0 = all cores. The result is the same whatever the number.
    int threads = 0;
    /// The misregistration between the two dates, m: the RMS displacement it gives a point (as a
    /// registration's check points report it). Its vertical share, residual / sqrt(3), is common to every
    /// cell and sets the systematic part of the volumes' intervals (see above). 0 = what the data show
    /// alone (setMeasuredErrors). Larger values widen the intervals; the volumes stay.
    double registration_residual = 0.0;
    ProgressCallback progress;  ///< volchange/common/progress.h; stages "volume: ..."

    bool IsValid(std::string* error) const;
  };

  /// One ground cell under the change; heights are local (add the shift's z for global).
  struct Cell {
    int ix = 0, iy = 0;
    double reference_height = 0, target_height = 0, height_change = 0;  ///< change = target - reference
    /// The cell's removed and added heights (>= 0; the volumes are s^2 times their sums over the cells of
    /// detected change, the rest VolumeInterval::undetected_m3): the negative
    /// and positive parts of its blocks' changes, blocks of a few points each, so that a cell that lost
    /// a car in one bay and gained one in the next counts both (added - removed = height_change).
    double removed_height = 0, added_height = 0;
    bool reference_filled = false;  ///< the reference had a hole here: height from neighbouring cells
    bool target_filled = false;     ///< likewise for the target
    /// Standard deviation of height_change from the two heights' independent errors (the systematic
    /// registration part is Summary::registration_sigma_m); 1.96 times it is the cell's level of detection.
    double height_change_sigma = 0;
  };

  struct Summary {
    double removed_m3 = 0.0, added_m3 = 0.0;  ///< both >= 0
    double grid_size = 0.0;
    bool grid_size_automatic = false;
    Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< local x,y of cell (0,0)'s corner
    int nx = 0, ny = 0;
    std::vector<Cell> cells;  ///< the cells touched by changed voxels (sorted by iy, ix), left-out ones excluded
    int cells_filled = 0;     ///< cells where one date's height came from neighbouring cells
    int cells_left_out = 0;   ///< holes with no measured neighbour: not counted in the volumes
    int hole_fill_rings = 0;  ///< the rings of cells Options::hole_fill_distance came to
    std::size_t changed_voxels = 0;
    std::size_t reference_points_used = 0, target_points_used = 0;  ///< top points that set heights
    std::size_t outliers_rejected = 0;
    /// The volumes with their 95% intervals (volume_interval.h; the model above).
    VolumeInterval removed_interval, added_interval;
    double registration_sigma_m = 0.0;  ///< the systematic vertical part used, m (1 sigma)
    double reference_noise_m = 0.0, target_noise_m = 0.0;  ///< each date's surface noise in a cell, m
    double median_level_of_detection_m = 0.0;  ///< median over the cells of 1.96 Cell::height_change_sigma
    int cells_below_detection = 0;             ///< cells whose |height_change| is under their level of detection
    /// Cells where a date holds two surfaces (a canopy or an overhang over ground it also saw): measured
    /// from the top one; the intervals reach the volumes from the lower ones (VolumeInterval::two_surface_*).
    int cells_two_surface = 0;
    /// What the user should know about these volumes, one sentence each: two-surface columns, when the
    /// choice of surface moves a volume by more than 1.96 of its sigmas.
    std::vector<std::string> warnings;
    double seconds = 0.0;
    std::string BriefReport() const;
    std::string FullReport() const;
  };

  void setOptions(const Options& options) { options_ = options; }
  const Options& options() const { return options_; }
  /// Kept by reference until compute(); both clouds must share one shift.
  void setReferenceCloud(const PointCloud& reference) { reference_ = &reference; }
  void setTargetCloud(const PointCloud& target) { target_ = &target; }
  /// The finest changed voxels (copied).
  void setChangedVoxels(const ChangedVoxels& finest_changed_voxels) { voxels_ = finest_changed_voxels; }
  /// What the pair's other stages measured of its errors (comparePair passes the detector's), 1 sigma, m.
  struct MeasuredErrors {
    /// The vertical misregistration between the dates; the intervals take the larger of it and
    /// Options::registration_residual's vertical share. 0 = none measured.
    double registration_sigma_m = 0.0;
    /// Each date's point noise, the floor under every cell's spread. 0 = the median spread of the date's
    /// cells of 3 points or more (over few cells, mostly edges, that is more than the noise).
    double point_noise_m = 0.0;
  };
  void setMeasuredErrors(const MeasuredErrors& errors) { measured_ = errors; }

  /// Throws volchange::Error on invalid options, missing or differently shifted clouds.
  Summary compute();

 private:
  Options options_;
  const PointCloud* reference_ = nullptr;
  const PointCloud* target_ = nullptr;
  ChangedVoxels voxels_;
  MeasuredErrors measured_;
};

/// Per-cell height change as a float32 GeoTIFF (GDAL; nodata where no change; geotransform in global
/// coordinates = local + shift) and as CSV (x,y,reference_height,target_height,height_change,
/// height_change_sigma; global).
void writeHeightChangeGeoTiff(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                              const Eigen::Vector3d& shift);
void writeHeightChangeCsv(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                          const Eigen::Vector3d& shift);

/// The nodata value of writeHeightChangeGeoTiff's band.
constexpr float kHeightChangeNodata = -9999.0f;

}  // namespace volchange
