#pragma once
/// \file
/// A synthetic multi-date UAV survey with known truth, for tests and benchmarks: textured planar faces of
/// a building, a crate and the ground, ray-cast (so z-buffered exactly) through the pinhole + distortion
/// model (OpenCV's undistortPoints gives each pixel's ray), seen by oblique blocks flown once per date.
///
/// Textures are functions of world position (the crate's of its own position), so what did not change
/// looks the same on every date; a demolished part leaves the ground and a new cut facade visible, and a
/// moved crate carries its texture with it: a changed structure whose tie points agree with each other
/// but not with the earlier date.
///
/// \code
///   SyntheticSceneOptions scene;           // 24 x 12 x 9 m building, crate, 90 x 90 m ground
///   SyntheticScene date2 = SyntheticScene::demolition(scene, 0.3, Eigen::Vector3d(2, 0, 0));
///   SyntheticBlockOptions flight;
///   std::vector<SyntheticCamera> cams = syntheticBlock(flight, 1);   // date index 1
///   cv::Mat image = date2.render(cams[0]);
/// \endcode

#include <volchange/registration/camera_model.h>

#include <opencv2/core.hpp>

#include <Eigen/Core>

#include <vector>

namespace volchange::registration {

struct SyntheticBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
  unsigned texture_seed = 1;
  /// Texture coordinates are taken relative to this point: the box's own corner for a movable object
  /// (its texture moves with it), the world origin for a building (a cut keeps the rest's texture).
  Eigen::Vector3d texture_origin = Eigen::Vector3d::Zero();

  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;
};

struct SyntheticSceneOptions {
  Eigen::Vector3d building_min{-12.0, -6.0, 0.0};
  Eigen::Vector3d building_max{12.0, 6.0, 9.0};
  Eigen::Vector3d crate_min{10.0, 12.0, 0.0};
  Eigen::Vector3d crate_max{14.0, 15.0, 2.5};
  double ground_half_size = 45.0;
  /// Zero: the demolished part is gone. Otherwise it re-appears displaced by this much, carrying its
  /// texture (material moved, a facade rebuilt beside its old place): change whose tie points agree with
  /// each other but not with the earlier date, which a joint adjustment can bend that date to fit. Keep
  /// x >= 0 so that it stays clear of the remaining building.
  Eigen::Vector3d demolished_part_offset = Eigen::Vector3d::Zero();
};

class SyntheticScene {
 public:
  std::vector<SyntheticBox> boxes;
  double ground_half_size = 45.0;
  unsigned ground_seed = 7;

  /// The site with the last \p removed_fraction of the building's length (along x) demolished (or moved,
  /// SyntheticSceneOptions::demolished_part_offset) and the crate moved by \p crate_offset.
  static SyntheticScene demolition(const SyntheticSceneOptions& options, double removed_fraction,
                                   const Eigen::Vector3d& crate_offset = Eigen::Vector3d::Zero());

  /// The removed part of the building for \p removed_fraction (empty box when 0).
  static SyntheticBox removedPart(const SyntheticSceneOptions& options, double removed_fraction);

  /// The first surface hit by the ray origin + t * direction; false when the ray misses everything.
  bool intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double* t,
                 double* intensity) const;

  /// Renders an 8-bit BGR image of \p camera's size with \p supersampling^2 rays per pixel and a little
  /// sensor noise (seeded by \p noise_seed, so renders are reproducible).
  cv::Mat render(const CameraIntrinsics& camera, const CameraPose& pose, int supersampling = 2,
                 unsigned noise_seed = 1) const;
  /// The same with the camera's rays computed beforehand (pixelRays): undistorting every sample costs
  /// more than casting it, and all the images of one camera share their rays.
  cv::Mat render(const CameraIntrinsics& camera, const std::vector<Eigen::Vector2d>& rays, const CameraPose& pose,
                 int supersampling, unsigned noise_seed) const;
};

/// The normalised ray (x/z, y/z in the camera) of each of the \p supersampling^2 samples of every pixel,
/// row after row: what SyntheticScene::render casts.
std::vector<Eigen::Vector2d> pixelRays(const CameraIntrinsics& camera, int supersampling);

struct SyntheticCamera {
  CameraIntrinsics intrinsics;
  CameraPose pose;
};

struct SyntheticBlockOptions {
  int width = 640;
  int height = 480;
  double focal_px = 560.0;   ///< date 0's; each later date's camera differs a little (self-calibration)
  int rows = 3;
  int cols = 4;
  double spacing_m = 9.0;    ///< between neighbouring camera stations
  double flying_height_m = 32.0;
  /// Cameras look at a point this fraction of the way from the nadir to the site centre, giving the
  /// convergent, oblique views of a UAV survey of a building.
  double convergence = 0.55;
  double position_jitter_m = 1.5;  ///< per date, so that no two dates share a station
  /// Draws the stations' jitter and headings: another seed is another flight over the same site.
  unsigned seed = 0;
  /// Rays per pixel side. 2 antialiases the 640 px images, whose finest texture spans ~5 pixels; a
  /// 2000 px block (texture over 15 pixels) renders 4 times faster with 1 and no visible aliasing.
  int supersampling = 2;
};

/// The cameras of date \p date_index: positions, orientations and intrinsics (distortion included).
std::vector<SyntheticCamera> syntheticBlock(const SyntheticBlockOptions& options, int date_index);

/// Ground sample distance at the flying height: the 1-GSD yardstick of the accuracy checks.
double syntheticGsd(const SyntheticBlockOptions& options);

}  // namespace volchange::registration
