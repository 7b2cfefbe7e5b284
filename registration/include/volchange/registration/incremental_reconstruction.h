#pragma once
/// \file
/// Incremental reconstruction of an ImageBlock, in COLMAP's stages: an initial pair chosen for its inliers
/// and its triangulation angle together (several tried when one fails), or, when the block holds the fixed
/// images of an earlier date, the tie points those images triangulate; then image after image, the one
/// whose visible tie points are most numerous and best spread first, by PnP; after each, its tracks
/// triangulated and completed, a local bundle adjustment about it, and a global one each time the block
/// has grown by a fraction, each followed by the removal of observations over a few pixels and of points
/// whose rays meet at too small an angle. Images that failed are tried again as the block grows.
///
/// \code
///   volchange::registration::ReconstructionOptions opt;
///   ReconstructionSummary s = reconstructIncrementally(block, opt);   // block: images, cameras, tracks
///   std::cout << s.BriefReport() << "\n";
/// \endcode

#include <volchange/common/progress.h>
#include <volchange/registration/bundle_adjustment.h>
#include <volchange/registration/image_block.h>
#include <volchange/registration/triangulation.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct ReconstructionOptions {
  TriangulationOptions triangulation;
  BundleAdjustmentOptions bundle;
  /// An image is registered by PnP only with this many 2D-3D inliers: fewer gives poses that a wrong
  /// match can swing.
  int min_pnp_inliers = 24;
  /// PnP RANSAC inlier threshold, working pixels: loose enough for an uncalibrated lens.
  double pnp_threshold_px = 4.0;
  /// Observations over this are removed after each adjustment while the block grows (working pixels).
  double max_error_px = 4.0;
  /// The final rounds remove observations over this: a tie point on a changed structure that the robust
  /// loss has pulled to within a few pixels is removed here.
  double final_max_error_px = 2.0;
  /// The final rounds' adjustments with plain squared residuals instead of bundle's robust loss (what
  /// COLMAP's global adjustment does once its filter has run): every observation left within
  /// final_max_error_px weighs alike. COLMAP's incremental mapper's losses (colmap_losses): soft-L1 in the
  /// local adjustments, plain squares in every global one (while the block grows and in the final
  /// rounds), in place of bundle's loss. Both off: on the Strecha splits (1200 px) they help a date 1
  /// that spans the whole walk and hurt one along half of it, whose focal length then drifts (Herz-Jesus-P8
  /// halves -0.26% -> -0.49%, date-2 median 20.8 -> 34.8 / 37.4 mm; fountain-P11 halves 12.6 -> 20.0 /
  /// 19.7; even-odd 16.6 -> 14.6 / 12.9 and 2.2 -> 1.6 / 1.4): the Huber loss at 1 px holds the weak block.
  bool final_squared_loss = false;
  bool colmap_losses = false;
  /// The initial pair needs this many points in front of both cameras and this median triangulation
  /// angle; among those that have them, a pair's score is its inliers, times its median angle over
  /// initial_good_angle_deg while that is below 1 (a narrow pair places its points poorly, a wide one
  /// has fewer matches: the product prefers neither extreme).
  int min_initial_points = 50;
  double min_initial_angle_deg = 3.0;
  double initial_good_angle_deg = 10.0;
  /// Initial pairs tried, best score first, until one gives a block holding min_model_fraction of the
  /// images; the largest block is kept. More tries cost a reconstruction each, and only when one fails.
  int max_initial_pairs = 4;
  double min_model_fraction = 0.5;
  /// Free images (besides the new one) of the local adjustment after each registration: those that share
  /// the most tie points with it. More is steadier, and slower on a large block.
  int local_bundle_images = 8;
  /// A global adjustment each time the number of registered images has grown by this factor (COLMAP's
  /// ba_global_images_ratio); every image of a small block until then gets one.
  double global_bundle_growth = 1.2;
  /// An image that failed is tried again once this many more of its tie points are triangulated (as a
  /// fraction of those it had), at most max_attempts times.
  double retry_growth = 0.2;
  int max_attempts = 4;
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

struct ReconstructionSummary {
  int images_registered = 0;
  int initial_pair_a = -1;  ///< block indices; -1 when the block started from fixed images
  int initial_pair_b = -1;
  int initial_pairs_tried = 0;
  int anchor_points = 0;    ///< tie points triangulated from the fixed images alone
  int observations_rejected = 0;
  int points_rejected_for_angle = 0;
  int tracks_merged = 0;             ///< tie points joined after the adjustments (mergeTracks)
  int adjustments = 0;
  int failed_adjustments = 0;       ///< Ceres found no usable solution: the block was put back
  int linear_solver_failures = 0;   ///< summed over the adjustments (BundleAdjustmentSummary)
  double reprojection_rmse_px = 0.0;
  BundleAdjustmentSummary final_adjustment;
  /// One line per step (image registered, adjustment run), in order.
  std::vector<std::string> steps;

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Reconstructs \p block in place. Images already registered and fixed stay as they are; the others
/// are registered when they can be, the rest keep registered == false with a note saying why (no
/// verified matches, too few tie points with the registered images, too few PnP inliers).
ReconstructionSummary reconstructIncrementally(ImageBlock& block, const ReconstructionOptions& options);

/// A tie point's position and its measured pixel in one image.
struct Correspondence2d3d {
  Eigen::Vector3d point;
  Eigen::Vector2d pixel;
};

/// PnP RANSAC (EPnP, options.pnp_threshold_px) and a Levenberg-Marquardt refinement on the inliers, with
/// \p image's intrinsics. Returns the number of inliers, 0 when fewer than options.min_pnp_inliers
/// (\p pose is set only on success); \p found gets the inliers RANSAC found either way.
int estimatePoseByPnp(const ImageBlock& block, int image, const std::vector<Correspondence2d3d>& correspondences,
                      const ReconstructionOptions& options, CameraPose* pose, int* found = nullptr);

/// Registers image \p image by PnP RANSAC on its observations of triangulated tie points accepted by
/// \p use_point (all when empty). Returns the number of inliers (0 when it failed); the pose is set only
/// on success; \p found as in estimatePoseByPnp.
int registerImageByPnp(ImageBlock& block, int image, const ReconstructionOptions& options,
                       const std::vector<char>& use_point = {}, int* found = nullptr);

/// The final adjustments with self-calibration, each followed by the removal of observations over the
/// threshold and of points seen at too small an angle, and by the completion and triangulation of the
/// tracks the removals or new images made possible; the last rounds use final_max_error_px. Returns the
/// observations removed.
int refineBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary);

/// Re-triangulation after the block changed: each triangulated point takes back the observations of its
/// track (TiePoint::matched) in registered images that reproject within \p max_error_px, and each
/// untriangulated track is triangulated from all its registered observations, those over the threshold
/// then dropped. Returns the points triangulated anew.
int completeAndTriangulate(ImageBlock& block, const TriangulationOptions& triangulation, double max_error_px);

}  // namespace volchange::registration
