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
///   there: nothing shows a change at a place one date did not see.
/// - A date with no surface point at all in the cell is a hole: its height is the mean of its heights
///   in the nearest ring of cells that has any (up to Options::hole_fill_distance away, clipped to this
///   cell's extent, not across a wall of that date), or the cell is left out and counted in
///   Summary::cells_left_out. A hole is never a drop to zero.
/// - Walls have no ground area: a cell whose date holds only wall points in the extent is a hole of that
///   date (its top would make a storey of the sliver a facade's foot covers). A 2.5D grid counts thin
///   walls and parapets by the cells their top surface covers: that is the limit of any projection to a
///   ground grid.

#include <volchange/common/point_cloud.h>
#include <volchange/common/progress.h>
#include <volchange/filters/changed_voxel.h>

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
    ProgressCallback progress;  ///< volchange/common/progress.h; stages "volume: ..."

    bool IsValid(std::string* error) const;
  };

  /// One ground cell under the change; heights are local (add the shift's z for global).
  struct Cell {
    int ix = 0, iy = 0;
    double reference_height = 0, target_height = 0, height_change = 0;  ///< change = target - reference
    bool reference_filled = false;  ///< the reference had a hole here: height from neighbouring cells
    bool target_filled = false;     ///< likewise for the target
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

  /// Throws volchange::Error on invalid options, missing or differently shifted clouds.
  Summary compute();

 private:
  Options options_;
  const PointCloud* reference_ = nullptr;
  const PointCloud* target_ = nullptr;
  ChangedVoxels voxels_;
};

/// Per-cell height change as a float32 GeoTIFF (GDAL; nodata where no change; geotransform in global
/// coordinates = local + shift) and as CSV (x,y,reference_height,target_height,height_change, global).
void writeHeightChangeGeoTiff(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                              const Eigen::Vector3d& shift);
void writeHeightChangeCsv(const std::string& path, const VolumeFromChangedVoxels::Summary& s,
                          const Eigen::Vector3d& shift);

/// The nodata value of writeHeightChangeGeoTiff's band.
constexpr float kHeightChangeNodata = -9999.0f;

}  // namespace volchange
