#pragma once
// One image as the dense stage sees it: an undistorted pinhole camera at the working size, its pose in
// the block's local frame, and the loading of its pixels (undistorted and downscaled with OpenCV).

#include <volchange/registration/camera_model.h>

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace volchange::dense {

struct DenseView {
  std::string name;
  std::string path;
  registration::CameraIntrinsics original;  ///< the model's camera, at the image's original size
  int width = 0;                            ///< working (undistorted, downscaled) size
  int height = 0;
  double f = 0.0;                           ///< pinhole focal length and principal point, working pixels
  double cx = 0.0;
  double cy = 0.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< world to camera
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::uintmax_t file_size = 0;             ///< for the depth cache's key
  std::int64_t file_time = 0;

  /// The working camera for \p original at most \p max_image_size on its longer side (0: original size).
  static DenseView make(const std::string& name, const std::string& path,
                        const registration::CameraIntrinsics& original, const registration::CameraPose& pose,
                        int max_image_size);

  Eigen::Vector3d toCamera(const Eigen::Vector3d& X) const { return R * X + t; }
  /// Working pixel of a point in camera coordinates (no check of z).
  Eigen::Vector2d projectCamera(const Eigen::Vector3d& Xc) const { return {f * Xc.x() / Xc.z() + cx, f * Xc.y() / Xc.z() + cy}; }
  /// The world point at z-depth \p depth through working pixel (u, v).
  Eigen::Vector3d backproject(double u, double v, double depth) const {
    const Eigen::Vector3d Xc((u - cx) / f * depth, (v - cy) / f * depth, depth);
    return R.transpose() * (Xc - t);
  }
  bool inside(const Eigen::Vector2d& uv, double margin = 0.0) const {
    return uv.x() >= -0.5 + margin && uv.y() >= -0.5 + margin && uv.x() < width - 0.5 - margin && uv.y() < height - 0.5 - margin;
  }

  /// Reads the image, checks its size against the camera, undistorts and downscales it: 8-bit BGR at
  /// the working size. Throws FileError when it cannot be read or has another size.
  cv::Mat loadColour() const;
};

/// The grey image (CV_32F, 0..255) of \p view at its working size.
cv::Mat loadGrey(const DenseView& view);

}  // namespace volchange::dense
