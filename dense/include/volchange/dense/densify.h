#pragma once
/// \file
/// Stage 2 of the method: a dense, coloured cloud from registered images, on the CPU.
///
/// For every image a depth and normal map by multi-view PatchMatch stereo (random planes within the
/// image's depth range, red/black propagation, random refinement; the cost is the bilateral-weighted NCC
/// of a plane-warped window, widened per pixel where the texture is coarse against the pixel, averaged
/// over the best of the source views), source views chosen from the
/// geometry (triangulation angle and overlap of the tie points, or of the view frusta when the model has
/// none), a geometric check of every depth against the source views' depth maps (forward-backward
/// reprojection and depth agreement), and the fusion of the consistent depths into points with colour,
/// normal and the number of views that agree (`scalar_views`). Images are undistorted and downscaled
/// with OpenCV. Depth maps are cached on disk keyed by everything they depend on, so a rerun redoes only
/// what changed. Results do not depend on the thread count.
///
/// \code
///   volchange::dense::DensifyOptions options;
///   options.max_image_size = 1200;
///   std::string error;
///   if (!options.IsValid(&error)) throw std::invalid_argument(error);
///   volchange::dense::DensifySummary summary =
///       volchange::dense::densify("d1/sparse", "d1/images", "d1/dense.ply", options);
///   std::cout << summary.BriefReport() << "\n";
/// \endcode

#include <volchange/common/progress.h>
#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace volchange::dense {

struct DensifyOptions {
  /// Images are downscaled so that their longer side is at most this many pixels (0: original size).
  /// Time and memory grow with the square of it; accuracy in metres with its inverse (the GSD).
  int max_image_size = 1600;
  /// Threads (<= 0: one per core). The result is the same whatever the count.
  int threads = 0;

  /// Source views matched against each reference image. More views fill more of the surface and reject
  /// more occlusions, at a cost linear in their number.
  int num_source_views = 5;
  /// The photometric cost of a hypothesis is the mean of its best this many source views' costs: views
  /// where the point is occluded or out of frame are left out. 1 accepts what a single view confirms
  /// (more noise); num_source_views demands every view (holes at occlusions).
  int best_k_views = 3;
  /// PatchMatch iterations (each a red and a black half-sweep with refinement). Below 4 large
  /// untextured-looking areas stay unconverged; above 8 little changes.
  int patch_match_iterations = 6;
  /// Half size of the NCC window, in pixels, and the step between its samples: radius 4 step 2 is a
  /// 5 x 5 sampling of a 9 x 9 window. A larger window matches weaker texture but rounds off edges.
  int ncc_window_radius = 4;
  int ncc_window_step = 2;
  /// Where the texture is coarse against the pixel (a weakly textured surface, or any surface at a fine
  /// GSD), the window at radius and step above sees a smooth ramp, whose NCC hardly changes along it, and
  /// matches nothing reliably. Per pixel, the window's radius, step and spatial sigma are then doubled,
  /// up to this many times (a power of two; 1: never), until the reference window differs enough from
  /// itself shifted by one step: the mean of its NCC with the window one step right and one step down is
  /// under ncc_max_self_similarity. The number of samples, hence the time, does not change; a widened
  /// window rounds off depth edges in smooth areas, where the fixed one would leave a hole or noise.
  int ncc_max_window_scale = 4;
  /// Lower widens fewer windows (sharper edges, holes in weak texture); higher widens more.
  double ncc_max_self_similarity = 0.8;
  /// Bilateral weights of the window: intensity difference (grey levels, 0..255) and distance (pixels)
  /// at which a sample's weight falls to exp(-1/2). Smaller colour sigma keeps depth edges sharp on
  /// textured edges, at the price of noisier costs.
  double ncc_sigma_color = 12.0;
  double ncc_sigma_spatial = 3.0;
  /// A depth whose cost (1 - NCC, in [0, 2]) is over this is dropped before the geometric check.
  double max_photometric_cost = 0.7;
  /// Source views whose triangulation angle with the reference (median over shared points) is under
  /// this are not used: depth precision falls with the angle.
  double min_triangulation_angle_deg = 1.5;

  /// Geometric consistency: a depth agrees with a source view when the point, projected into the
  /// source, back-projected with the source's depth and projected again, lands within this many pixels
  /// of where it started...
  double max_reprojection_error_px = 1.0;
  /// ...and the two depths differ by at most this fraction.
  double max_relative_depth_difference = 0.01;
  /// A point is kept when at least this many views (the reference included) agree on it. 2 keeps more
  /// surface and more outliers; 3 or more is cleaner.
  int min_views = 3;

  /// Where the depth maps are kept between runs; empty: the folder `depth` beside the output cloud.
  std::string depth_cache_dir;
  /// False: nothing is read from or written to the cache.
  bool use_depth_cache = true;
  /// Seeds the random initialisation and refinement (per pixel: the result does not depend on threads).
  unsigned seed = 1;

  /// True when every option is in range; otherwise false with the reason in \p error.
  bool IsValid(std::string* error) const;
};

/// What happened to one image.
struct DensifyImageReport {
  std::string name;
  bool used = false;       ///< a depth map was computed (or read from the cache) and fused
  std::string skip_reason; ///< why not, when !used
  int width = 0;           ///< working size
  int height = 0;
  std::vector<std::string> source_views;
  double depth_min = 0.0;  ///< depth range searched, model units
  double depth_max = 0.0;
  bool from_cache = false;
  std::size_t depth_pixels = 0;       ///< valid after the photometric filter
  std::size_t consistent_pixels = 0;  ///< agreeing with at least min_views - 1 source views
  double seconds = 0.0;               ///< PatchMatch time (0 when cached)
};

struct DensifySummary {
  std::vector<DensifyImageReport> images;
  int images_used = 0;
  int images_skipped = 0;
  int depth_maps_computed = 0;
  int depth_maps_from_cache = 0;
  std::size_t points = 0;
  /// Median over the used images of the ground sampling distance at the working size (the median
  /// depth over the focal length in working pixels), model units: the yardstick of the accuracy.
  double median_gsd = 0.0;
  /// Global = local + shift: the PLY holds global coordinates in double.
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  std::string output_ply;
  double seconds_preparation = 0.0;  ///< reading, undistorting, view selection
  double seconds_depth = 0.0;        ///< PatchMatch
  double seconds_fusion = 0.0;       ///< geometric check, fusion and writing
  double seconds_total = 0.0;

  /// One line: images used/skipped, points, time.
  std::string BriefReport() const;
  /// Per image: size, source views, depth range, pixels, cache, time; the skipped ones with the reason.
  std::string FullReport() const;
};

/// Densifies the COLMAP text model in \p sparse_dir (cameras.txt, images.txt, points3D.txt, which may
/// have no point) whose images are in \p images_dir, and writes \p output_ply (binary, x y z in double in
/// the model's frame, nx ny nz, red green blue, scalar_views) atomically. Throws volchange::Error naming
/// the file and line for a bad model, a missing or unreadable image, or invalid options; nothing is
/// written then. \p progress gets "densify: <stage>" and the fraction done.
DensifySummary densify(const std::string& sparse_dir, const std::string& images_dir, const std::string& output_ply,
                       const DensifyOptions& options = DensifyOptions(), const ProgressCallback& progress = {});

/// The same for a block already in memory: its registered images (read from BlockImage::path), cameras
/// at the images' original size, poses in a local frame with global = local + \p shift, and its
/// triangulated tie points (none: the depth ranges and neighbours come from the cameras alone).
DensifySummary densify(const registration::ImageBlock& block, const Eigen::Vector3d& shift,
                       const std::string& output_ply, const DensifyOptions& options = DensifyOptions(),
                       const ProgressCallback& progress = {});

}  // namespace volchange::dense
