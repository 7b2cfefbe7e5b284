#pragma once
/// \file
/// The camera model every image-registration component shares: OpenCV's pinhole with radial k1 k2 k3 and
/// tangential p1 p2 distortion, one focal length (square pixels), pixel coordinates of the working
/// (possibly downscaled) image with (0, 0) at the centre of the top-left pixel, as OpenCV has it.
///
/// \code
///   volchange::registration::CameraIntrinsics cam = CameraIntrinsics::fromFocal(1000, 1500, 1200.0);
///   volchange::registration::CameraPose pose = CameraPose::fromRotationAndCentre(R, C);
///   Eigen::Vector2d uv;
///   bool in_front = cam.project(pose, X, &uv);
/// \endcode

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>

namespace volchange::registration {

/// Focal length, principal point and distortion of one camera, in pixels of the working image.
struct CameraIntrinsics {
  enum Param { kFocal = 0, kCx, kCy, kK1, kK2, kK3, kP1, kP2, kNumParams };

  int width = 0;   ///< working image size (after downscaling)
  int height = 0;
  /// Original pixels per working pixel: features are measured at the working size, exports are at the
  /// original size (x_original = (x_working + 0.5) * scale - 0.5).
  double scale_to_original = 1.0;
  std::array<double, kNumParams> params{};

  static CameraIntrinsics fromFocal(int width, int height, double focal_px, double scale_to_original = 1.0);

  double focal() const { return params[kFocal]; }

  /// Projects a point given in camera coordinates; false when it is behind the camera.
  bool projectCamera(const Eigen::Vector3d& X_cam, Eigen::Vector2d* uv) const;
  /// Projects a world point through \p pose.
  bool project(const struct CameraPose& pose, const Eigen::Vector3d& X, Eigen::Vector2d* uv) const;
  /// The normalised ray (x/z, y/z) of a measured pixel (the distortion inverted iteratively).
  Eigen::Vector2d undistortToNormalized(const Eigen::Vector2d& uv) const;

  /// The same camera at the original image size, as exported.
  CameraIntrinsics atOriginalSize() const;
};

/// Pinhole + OpenCV distortion, templated for Ceres' automatic differentiation. \p p follows
/// CameraIntrinsics::Param; \p x_cam is a point in camera coordinates (z forward).
template <typename T>
void distortAndProject(const T* p, const T* x_cam, T* uv) {
  const T x = x_cam[0] / x_cam[2];
  const T y = x_cam[1] / x_cam[2];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (p[CameraIntrinsics::kK1] + r2 * (p[CameraIntrinsics::kK2] + r2 * p[CameraIntrinsics::kK3]));
  const T p1 = p[CameraIntrinsics::kP1], p2 = p[CameraIntrinsics::kP2];
  const T xd = x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x);
  const T yd = y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y;
  uv[0] = p[CameraIntrinsics::kFocal] * xd + p[CameraIntrinsics::kCx];
  uv[1] = p[CameraIntrinsics::kFocal] * yd + p[CameraIntrinsics::kCy];
}

/// World-to-camera rigid motion, x_cam = R * X + t, stored as angle-axis + translation (Ceres' layout).
struct CameraPose {
  std::array<double, 6> params{};  ///< angle-axis [0..2], translation [3..5]

  Eigen::Matrix3d rotation() const;  ///< world to camera
  Eigen::Vector3d translation() const { return {params[3], params[4], params[5]}; }
  Eigen::Vector3d centre() const { return -rotation().transpose() * translation(); }
  Eigen::Vector3d toCamera(const Eigen::Vector3d& X) const { return rotation() * X + translation(); }

  static CameraPose fromRotationAndTranslation(const Eigen::Matrix3d& R_world_to_cam, const Eigen::Vector3d& t);
  static CameraPose fromRotationAndCentre(const Eigen::Matrix3d& R_world_to_cam, const Eigen::Vector3d& centre);
};

/// Photogrammetric omega, phi, kappa in degrees: M = R3(kappa) R2(phi) R1(omega) maps world axes to
/// the photogrammetric image frame (x right, y up, z towards the viewer), so a nadir image with its top
/// towards +y has (0, 0, 0).
Eigen::Vector3d omegaPhiKappaDegrees(const Eigen::Matrix3d& R_world_to_cam);

/// Angle in degrees of the rotation taking \p a to \p b.
double rotationAngleDegrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace volchange::registration
