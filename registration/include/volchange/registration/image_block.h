#pragma once
/// \file
/// A block of images under registration: cameras (one per date and image size, self-calibrated),
/// images with their features, GPS prior and pose, and tie points with their observations. A registered
/// date is an ImageBlock of that date's images alone; registering the next date builds a block of the
/// previous date's images (fixed) and the new ones.

#include <volchange/registration/camera_model.h>
#include <volchange/registration/feature_matching.h>
#include <volchange/registration/image_features.h>
#include <volchange/registration/image_priors.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace volchange::registration {

struct BlockCamera {
  CameraIntrinsics intrinsics;
  int date = 0;
  bool fixed = false;  ///< calibrated in an earlier date: held constant
  /// The principal point a calibration gave (working pixels), what the self-calibration tests a shift
  /// against and holds when the block does not determine it; the image centre when unset.
  std::optional<Eigen::Vector2d> principal_point_prior;
};

struct BlockImage {
  std::string name;  ///< file name, as in the COLMAP model and the outputs
  std::string path;  ///< where to read it
  int date = 0;
  int camera = 0;    ///< index into ImageBlock::cameras
  ImageFeatures features;
  PositionPrior prior;
  CameraPose pose;
  bool registered = false;
  bool fixed = false;  ///< its pose belongs to an earlier date: held constant
  /// Why it is not registered, or what was done to its pose ("re-estimated from ..."); empty otherwise.
  std::string note;
};

struct Observation {
  int image = 0;
  int feature = 0;
};

/// A track of matched features; a tie point once triangulated.
struct TiePoint {
  /// The observations in use: those of the track, less the ones rejected as outliers.
  std::vector<Observation> observations;
  /// The track as built from the matches (empty: the same as observations), from which re-triangulation
  /// takes observations back once the block has moved enough to explain them.
  std::vector<Observation> matched;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  bool triangulated = false;
};

/// Two images' geometrically verified matches.
struct VerifiedPair {
  int image_a = 0;
  int image_b = 0;
  FeatureMatches matches;
};

struct ImageBlock {
  std::vector<BlockCamera> cameras;
  std::vector<BlockImage> images;
  std::vector<TiePoint> points;
  std::vector<VerifiedPair> pairs;

  const CameraIntrinsics& intrinsicsOf(int image) const { return cameras[images[image].camera].intrinsics; }
  Eigen::Vector2d measured(const Observation& o) const {
    return images[o.image].features.keypoints[o.feature].cast<double>();
  }
  /// Reprojection error in pixels of \p o against \p X; infinity when behind the camera.
  double reprojectionError(const Observation& o, const Eigen::Vector3d& X) const;

  /// Triangulated points with at least two observations in registered images, one of them in a free
  /// (not fixed) image: what the BA adjusts.
  std::vector<int> adjustablePoints() const;
  /// Removes the observations of registered images that reproject over \p max_error_px, then drops tie
  /// points left with fewer than two registered observations. Returns the observations removed.
  int removeObservationsOver(double max_error_px);
  /// Root mean square reprojection error over every observation of a registered image, in pixels.
  double reprojectionRmse() const;
  /// Number of registered images of \p date (all dates when negative).
  int registeredCount(int date = -1) const;
};

}  // namespace volchange::registration
