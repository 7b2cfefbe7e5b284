#pragma once
// The reprojection residual of one observation, shared by the bundle adjustment and the precision of
// its intrinsics, so that both differentiate the same model.

#include <volchange/registration/camera_model.h>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

namespace volchange::registration {

struct ReprojectionCost {
  explicit ReprojectionCost(const Eigen::Vector2d& m) : measured(m) {}
  template <typename T>
  bool operator()(const T* pose, const T* intrinsics, const T* point, T* residual) const {
    T x_cam[3];
    ceres::AngleAxisRotatePoint(pose, point, x_cam);
    x_cam[0] += pose[3];
    x_cam[1] += pose[4];
    x_cam[2] += pose[5];
    if (x_cam[2] <= T(1e-9)) x_cam[2] = T(1e-9);  // a point swinging behind the camera: keep it finite
    T uv[2];
    distortAndProject(intrinsics, x_cam, uv);
    residual[0] = uv[0] - T(measured.x());
    residual[1] = uv[1] - T(measured.y());
    return true;
  }

  /// Pose (6), intrinsics (CameraIntrinsics::kNumParams) and point (3) blocks, in that order.
  static ceres::CostFunction* create(const Eigen::Vector2d& measured) {
    return new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6, CameraIntrinsics::kNumParams, 3>(
        new ReprojectionCost(measured));
  }

  Eigen::Vector2d measured;
};

}  // namespace volchange::registration
