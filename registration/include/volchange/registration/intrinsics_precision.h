#pragma once
/// \file
/// How well a bundle adjustment determines each camera's intrinsics: their marginal covariance, the
/// poses and tie points eliminated (the reduced camera system), scaled by the a-posteriori variance of
/// unit weight. It says whether a block can tell its principal point from its poses: a few images of one
/// facade cannot, a convergent block or many images can.
///
/// \code
///   const std::vector<int> params = {CameraIntrinsics::kFocal, CameraIntrinsics::kCx, CameraIntrinsics::kCy};
///   std::vector<IntrinsicsPrecision> p = intrinsicsPrecision(block, params, 1.0);
///   if (p[0].valid) std::cout << "sigma cx " << p[0].sigma(CameraIntrinsics::kCx) << " px\n";
/// \endcode

#include <volchange/registration/image_block.h>

#include <Eigen/Core>

#include <vector>

namespace volchange::registration {

struct IntrinsicsPrecision {
  bool valid = false;               ///< false for a fixed camera or one no free image uses
  std::vector<int> parameters;      ///< CameraIntrinsics::Param of the covariance's rows and columns
  Eigen::MatrixXd covariance;       ///< in the parameters' units (working pixels for f, cx, cy)
  double sigma0_px = 0.0;           ///< a-posteriori standard deviation of an image coordinate
  int redundancy = 0;               ///< observations minus unknowns

  /// Standard deviation of one parameter; -1 when it is not among \p parameters or not valid.
  double sigma(int param) const;
  /// Sub-covariance of \p params (each must be in parameters).
  Eigen::MatrixXd subCovariance(const std::vector<int>& params) const;
};

/// The precision of \p parameters of every free camera of \p block at its current estimate, as if they
/// were all adjusted with the free poses and the adjustable tie points (fixed images and cameras held,
/// or, with none fixed, the datum of a free network left out: intrinsics do not depend on it).
/// Observations are weighted as the Huber loss of scale \p loss_scale_px weighs them at the solution.
/// Indexed by camera.
std::vector<IntrinsicsPrecision> intrinsicsPrecision(const ImageBlock& block, const std::vector<int>& parameters,
                                                     double loss_scale_px);

}  // namespace volchange::registration
