#pragma once
/// \file
/// Bundle adjustment of an ImageBlock in Ceres: poses, tie points and per-camera self-calibration, with
/// the images and cameras of earlier dates held constant (constant parameter blocks).
///
/// \code
///   volchange::registration::BundleAdjustmentOptions opt;
///   opt.refine_intrinsics = true;
///   BundleAdjustmentSummary s = adjustBundle(block, opt);
///   std::cout << s.BriefReport() << "\n";
/// \endcode

#include <volchange/registration/image_block.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct BundleAdjustmentOptions {
  /// The residuals' loss: Huber (quadratic to loss_scale_px, linear beyond), soft-L1 (COLMAP's local
  /// adjustment: smooth, sqrt-like beyond the scale) or plain squares (the maximum-likelihood estimate
  /// under Gaussian image noise once the outliers are gone, COLMAP's global adjustment after its outlier
  /// filter; a wrong tie point left in the block pulls at full weight).
  enum class Loss { Huber, SoftL1, Squared };
  Loss loss = Loss::Huber;
  /// The robust losses' scale in working pixels: residuals beyond it pull less. Smaller is more robust
  /// but slows convergence from a poor start.
  double loss_scale_px = 1.0;
  /// Self-calibration: off while a block is being built (too few images to separate the calibration
  /// from the poses), on for the final adjustments.
  bool refine_intrinsics = false;
  bool refine_focal = true;
  /// Off (COLMAP's default too): the principal point stays where it was given (a calibration's, else the
  /// image centre). Few images along one line cannot tell it from a common tilt of every pose, and the
  /// significance test below, on real images, keeps a shift of 3 of its sigmas that is not there (Strecha
  /// fountain-P11 even/odd, 6 images: 9 px in y, every date-1 camera tilted 0.16 deg; held: 0.05 deg,
  /// date-2 median centre error 5.4 -> 3.6 mm with date 1 on the truth by centres and orientations).
  /// On when a convergent block determines an offset the calibration does not give (then tested).
  bool refine_principal_point = false;
  bool refine_radial = true;      ///< k1 k2
  bool refine_k3 = false;         ///< k3 only for wide-angle lenses: it overfits on others
  bool refine_tangential = true;  ///< p1 p2
  /// The distortion and decentering parameters (k1 k2 (k3), principal point, p1 p2) trade off against
  /// the poses unless the block determines them (convergent or rotated views, many images, tie points out
  /// to the image corners). After a self-calibrating adjustment each camera's estimate of each group,
  /// as a shift from its null value (no distortion, the image centre), is tested against its marginal
  /// covariance (chi-square at this level); a shift the block cannot tell from noise is put back, held,
  /// and the block adjusted again. Smaller keeps fewer groups (safer on a weak block, biased where the
  /// lens really is distorted or decentred, as a 15 px offset tilts every pose by offset / focal); 0 keeps
  /// every estimate. One extra adjustment when a test fails.
  double calibration_significance = 0.01;
  int max_iterations = 100;
  /// Ceres stops when an iteration lowers the cost by less than this fraction of it. Smaller follows
  /// the weakly determined directions of a block further (more iterations).
  double function_tolerance = 1e-6;
  /// Ceres threads. More is faster on large blocks, but the Schur complement is summed in an order that
  /// depends on the threads, so results are bit-identical only at 1.
  int num_threads = 1;

  bool IsValid(std::string* error) const;
};

struct BundleAdjustmentSummary {
  int images = 0;        ///< registered images adjusted (free)
  int fixed_images = 0;  ///< registered images held constant
  int points = 0;
  int observations = 0;
  double initial_rmse_px = 0.0;
  double final_rmse_px = 0.0;
  double seconds = 0.0;
  bool converged = false;
  /// Ceres failed (no usable solution): the block was put back as it was before the adjustment.
  bool failed = false;
  /// Steps Ceres' linear solver could not compute (an indefinite or rank-deficient reduced camera matrix,
  /// "CHOLMOD warning: Matrix not positive definite"): Levenberg-Marquardt raises its damping and goes on,
  /// so they cost iterations, not the result. Counted here rather than printed.
  int linear_solver_failures = 0;
  /// What Ceres logged through glog during the adjustment (kept here, never on stderr), the first
  /// kMaxSolverMessages of them.
  std::vector<std::string> solver_messages;
  int solver_message_count = 0;
  static constexpr int kMaxSolverMessages = 5;
  std::string solver_report;  ///< Ceres' FullReport
  /// Per self-calibrated camera and tested group: its shift, standard deviations, p-value, kept or held.
  std::string calibration_report;

  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Adjusts every registered image and every adjustable tie point of \p block. With no fixed image, the
/// first registered image is held constant to remove the free network's rotation and translation (its
/// scale is left to the solver's damping; the datum is set afterwards by the GPS similarity).
BundleAdjustmentSummary adjustBundle(ImageBlock& block, const BundleAdjustmentOptions& options);

}  // namespace volchange::registration
