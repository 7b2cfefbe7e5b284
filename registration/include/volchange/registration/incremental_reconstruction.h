#pragma once
/// \file
/// Incremental reconstruction of an ImageBlock: an initial pair (or, when the block holds the fixed
/// images of an earlier date, the tie points those images triangulate), then image after image by PnP,
/// triangulation, bundle adjustments, and the repeated removal of observations over a few pixels.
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
  /// The initial pair needs this many triangulated points and this median triangulation angle.
  int min_initial_points = 50;
  double min_initial_angle_deg = 3.0;
  ProgressCallback progress;

  bool IsValid(std::string* error) const;
};

struct ReconstructionSummary {
  int images_registered = 0;
  int initial_pair_a = -1;  ///< block indices; -1 when the block started from fixed images
  int initial_pair_b = -1;
  int anchor_points = 0;    ///< tie points triangulated from the fixed images alone
  int observations_rejected = 0;
  int adjustments = 0;
  double reprojection_rmse_px = 0.0;
  BundleAdjustmentSummary final_adjustment;
  /// One line per step (image registered, adjustment run), in order.
  std::vector<std::string> steps;

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Reconstructs \p block in place. Images already registered and fixed stay as they are; the others
/// are registered when they can be, the rest keep registered == false with a note saying why.
ReconstructionSummary reconstructIncrementally(ImageBlock& block, const ReconstructionOptions& options);

/// A tie point's position and its measured pixel in one image.
struct Correspondence2d3d {
  Eigen::Vector3d point;
  Eigen::Vector2d pixel;
};

/// PnP RANSAC (EPnP, options.pnp_threshold_px) and a Levenberg-Marquardt refinement on the inliers, with
/// \p image's intrinsics. Returns the number of inliers, 0 when fewer than options.min_pnp_inliers
/// (\p pose is set only on success).
int estimatePoseByPnp(const ImageBlock& block, int image, const std::vector<Correspondence2d3d>& correspondences,
                      const ReconstructionOptions& options, CameraPose* pose);

/// Registers image \p image by PnP RANSAC on its observations of triangulated tie points accepted by
/// \p use_point (all when empty). Returns the number of inliers (0 when it failed); the pose is set only
/// on success.
int registerImageByPnp(ImageBlock& block, int image, const ReconstructionOptions& options,
                       const std::vector<char>& use_point = {});

/// The final adjustments with self-calibration, each followed by the removal of observations over the
/// threshold and the triangulation of tracks the removals or new images made possible; the last rounds
/// use final_max_error_px. Returns the observations removed.
int refineBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary);

}  // namespace volchange::registration
