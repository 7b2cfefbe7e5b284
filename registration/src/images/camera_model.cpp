#include <volchange/registration/camera_model.h>

#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>

namespace volchange::registration {

CameraIntrinsics CameraIntrinsics::fromFocal(int width, int height, double focal_px, double scale_to_original) {
  CameraIntrinsics c;
  c.width = width;
  c.height = height;
  c.scale_to_original = scale_to_original;
  c.params[kFocal] = focal_px;
  c.params[kCx] = 0.5 * (width - 1);
  c.params[kCy] = 0.5 * (height - 1);
  return c;
}

bool CameraIntrinsics::projectCamera(const Eigen::Vector3d& X_cam, Eigen::Vector2d* uv) const {
  if (X_cam.z() <= 0.0) return false;
  distortAndProject(params.data(), X_cam.data(), uv->data());
  return true;
}

bool CameraIntrinsics::project(const CameraPose& pose, const Eigen::Vector3d& X, Eigen::Vector2d* uv) const {
  return projectCamera(pose.toCamera(X), uv);
}

Eigen::Vector2d CameraIntrinsics::undistortToNormalized(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d d((uv.x() - params[kCx]) / params[kFocal], (uv.y() - params[kCy]) / params[kFocal]);
  // Gauss-Newton on the forward model: converges in a few steps for any distortion a lens really has,
  // where the fixed-point iteration OpenCV uses can stall at the image corners.
  Eigen::Vector2d x = d;
  for (int it = 0; it < 20; ++it) {
    const double eps = 1e-7;
    auto forward = [&](const Eigen::Vector2d& n) {
      const double X[3] = {n.x(), n.y(), 1.0};
      Eigen::Vector2d out;
      distortAndProject(params.data(), X, out.data());
      return Eigen::Vector2d((out.x() - params[kCx]) / params[kFocal], (out.y() - params[kCy]) / params[kFocal]);
    };
    const Eigen::Vector2d f = forward(x) - d;
    if (f.squaredNorm() < 1e-24) break;
    Eigen::Matrix2d J;
    J.col(0) = (forward(x + Eigen::Vector2d(eps, 0)) - forward(x)) / eps;
    J.col(1) = (forward(x + Eigen::Vector2d(0, eps)) - forward(x)) / eps;
    x -= J.inverse() * f;
  }
  return x;
}

CameraIntrinsics CameraIntrinsics::atOriginalSize() const {
  CameraIntrinsics c = *this;
  const double s = scale_to_original;
  c.width = static_cast<int>(std::lround(width * s));
  c.height = static_cast<int>(std::lround(height * s));
  c.scale_to_original = 1.0;
  c.params[kFocal] = params[kFocal] * s;
  c.params[kCx] = (params[kCx] + 0.5) * s - 0.5;
  c.params[kCy] = (params[kCy] + 0.5) * s - 0.5;
  return c;
}

Eigen::Matrix3d CameraPose::rotation() const {
  Eigen::Matrix<double, 3, 3, Eigen::ColMajor> R;
  ceres::AngleAxisToRotationMatrix(params.data(), ceres::ColumnMajorAdapter3x3(R.data()));
  return R;
}

CameraPose CameraPose::fromRotationAndTranslation(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  CameraPose p;
  const Eigen::Matrix<double, 3, 3, Eigen::ColMajor> Rc = R;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(Rc.data()), p.params.data());
  p.params[3] = t.x();
  p.params[4] = t.y();
  p.params[5] = t.z();
  return p;
}

CameraPose CameraPose::fromRotationAndCentre(const Eigen::Matrix3d& R, const Eigen::Vector3d& centre) {
  return fromRotationAndTranslation(R, -R * centre);
}

Eigen::Vector3d omegaPhiKappaDegrees(const Eigen::Matrix3d& R_world_to_cam) {
  // OpenCV camera axes (y down, z forward) to the photogrammetric ones (y up, z backward).
  const Eigen::Matrix3d M = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal() * R_world_to_cam;
  const double phi = std::asin(std::clamp(M(2, 0), -1.0, 1.0));
  const double omega = std::atan2(-M(2, 1), M(2, 2));
  const double kappa = std::atan2(-M(1, 0), M(0, 0));
  const double deg = 180.0 / M_PI;
  return {omega * deg, phi * deg, kappa * deg};
}

double rotationAngleDegrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  // acos of the trace loses small angles (cos is flat at 0) and reads 0 whenever a matrix given to six
  // digits is orthonormal only to 1e-6; the sine from the skew part keeps them.
  const Eigen::Matrix3d r = a.transpose() * b;
  const double s = 0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)).norm();
  const double c = (r.trace() - 1.0) * 0.5;
  return std::atan2(s, c) * 180.0 / M_PI;
}

}  // namespace volchange::registration
