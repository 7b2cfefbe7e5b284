#pragma once
/// \file
/// Strecha's real image sets with ground-truth cameras (../shared/data/strecha, see ../shared/README.md),
/// for the tests and benches: a set's images and true cameras read into the project's camera types, the
/// two-date splits the registration is measured on, and a textured planar object (a wall or a box) painted
/// into chosen images through the true cameras, its exact geometry returned for the checks.
///
/// \code
///   const volchange::strecha::StrechaSet set = volchange::strecha::readStrechaSet(shared + "/strecha/fountain-P11");
///   const auto dates = volchange::strecha::splitDates(set, volchange::strecha::Split::EvenOdd);
///   const auto object = volchange::strecha::boxInFrontOfScene(set, dates[1], 0.25);
///   const auto rendered = volchange::strecha::renderObjectIntoImages(set, object, dates[1], work + "/images");
///   // rendered.image_dir holds every image of the set, date 2's with the box painted in.
/// \endcode

#include <volchange/registration/camera_model.h>
#include <volchange/registration/progressive_implicit_registration.h>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace volchange::strecha {

/// One image's true camera, as gt_dense_cameras/NAME.camera has it.
struct TrueCamera {
  std::string name;  ///< the image's file name ("0000.jpg")
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< fx and fy differ by ~0.2%: kept as published
  Eigen::Vector3d radial = Eigen::Vector3d::Zero();  ///< zero: the images are published undistorted
  registration::CameraPose pose;  ///< world to camera
  int width = 0, height = 0;

  Eigen::Matrix3d rotation() const { return pose.rotation(); }  ///< world to camera
  Eigen::Vector3d centre() const { return pose.centre(); }
  /// The project's model (one focal length: the mean of fx and fy) at the original size.
  registration::CameraIntrinsics intrinsics() const;
  /// Exact pinhole projection through K (both focal lengths); false behind the camera.
  bool project(const Eigen::Vector3d& X, Eigen::Vector2d* uv) const;
  /// The unit ray through pixel \p uv (OpenCV's pixel convention, as K), in the world frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& uv) const;
};

struct StrechaSet {
  std::string root;  ///< the set's folder
  std::string name;  ///< "fountain-P11"
  std::vector<TrueCamera> cameras;  ///< sorted by image name
  /// The file's rotation is camera to world (its columns are the camera axes): settled from the data, the
  /// optical axes meet in front of every camera only one way round.
  bool rotation_was_transposed = false;
  /// max |R R^T - I| of the published rotations (six digits); they are re-orthonormalised.
  double orthonormality_error = 0.0;

  std::string imagePath(const std::string& image) const { return root + "/images/" + image; }
  const TrueCamera& camera(const std::string& image) const;  ///< throws std::out_of_range naming it
  std::vector<std::string> imageNames() const;
  /// The focal length of images/K.txt (mean of fx, fy), original pixels.
  double focal() const;
  /// The point nearest every optical axis, and the cameras' mean distance to it (the scene's distance).
  Eigen::Vector3d axesMeetingPoint() const;
  double sceneDistance() const;
};

/// Reads DIR/images (the image names) and DIR/gt_dense_cameras/*.camera. Throws std::runtime_error naming
/// the file and what was expected when a camera is missing, short or not a rotation.
StrechaSet readStrechaSet(const std::string& dir);

/// The two "dates" of a set: alternate images (even / odd, in name order) or the first and second halves
/// (the first gets the middle image of an odd count).
enum class Split { EvenOdd, Halves };
/// "even-odd" or "halves"; throws std::invalid_argument otherwise.
Split parseSplit(const std::string& text);
const char* splitName(Split split);
std::array<std::vector<std::string>, 2> splitDates(const StrechaSet& set, Split split);

/// A registration date of \p images: priors = the true centres plus Gaussian noise of \p prior_sigma_m
/// (drawn from \p rng in the images' order), focal prior = \p focal_prior_px for all. The image paths are
/// \p image_dir / NAME (the set's own images when empty).
registration::DateInput dateInput(const StrechaSet& set, const std::vector<std::string>& images, const std::string& date_name,
                                  double prior_sigma_m, double focal_prior_px, std::mt19937* rng,
                                  const std::string& image_dir = "");

/// A planar rectangle: origin + s * u + t * v for s in [0, width], t in [0, height] (u, v orthonormal).
/// Its texture is a function of (s, t) and the seed alone, so every view sees the same surface.
struct PlanarFace {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
  double width = 1.0, height = 1.0;
  unsigned seed = 1;
  double cell = 0.25;  ///< the texture's coarsest cell, metres (the box's: its width / 6)

  Eigen::Vector3d normal() const { return u.cross(v); }
  std::array<Eigen::Vector3d, 4> corners() const;
  /// The ray's hit (distance along \p dir, unit) in the rectangle; false when it misses or is behind.
  bool intersect(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double* distance, Eigen::Vector2d* st) const;
  /// Distance from \p X to the rectangle (not the infinite plane).
  double distance(const Eigen::Vector3d& X) const;
  /// The texture's BGR colour at (s, t) metres: value noise over five octaves from \p cell down to
  /// cell / 16, one independent field per channel; smooth, so that 2 x 2 supersampling does not alias.
  cv::Vec3b colour(const Eigen::Vector2d& st) const;
};

/// A wall (one face) or a box (its five faces but the bottom).
struct PlanarObject {
  std::vector<PlanarFace> faces;
  /// Distance from \p X to the object's surface.
  double distance(const Eigen::Vector3d& X) const;
  /// Volume of the box (its faces' extents), zero for a wall.
  double volume() const;
};

/// A box standing in front of the scene: its front face square to the mean viewing direction of
/// \p images, centred on their optical axes at \p depth_fraction of the way from the cameras to the scene,
/// sized so that it covers about \p coverage of those images' area (their median), as deep as it is wide /
/// 2. \p seed varies the texture.
PlanarObject boxInFrontOfScene(const StrechaSet& set, const std::vector<std::string>& images, double coverage,
                               double depth_fraction = 0.5, unsigned seed = 1);
/// The same placement as a single wall (the box's front face).
PlanarObject wallInFrontOfScene(const StrechaSet& set, const std::vector<std::string>& images, double coverage,
                                double depth_fraction = 0.5, unsigned seed = 1);

/// Paints \p object over \p image (BGR, the camera's size, or a scaled copy of it) through \p camera: in
/// front of the whole scene, 2 x 2 samples per pixel. Returns the fraction of pixels covered; \p mask
/// (CV_8U, 255 = object) when given.
double paintObject(const TrueCamera& camera, const PlanarObject& object, cv::Mat* image, cv::Mat* mask = nullptr);

struct RenderedImages {
  std::string image_dir;  ///< every image of the set: the painted ones written, the others linked
  PlanarObject object;
  std::map<std::string, double> coverage;  ///< per painted image, fraction of its pixels
  std::vector<std::string> painted;  ///< the images the object is seen in (coverage > 0)
};

/// Writes \p out_dir with every image of \p set: the object painted into each of \p images that sees it
/// (JPEG, quality 95), the others symbolic links to the originals. Written to a sibling folder first and
/// renamed, so that a failure leaves nothing half-written. Throws std::runtime_error on I/O failure.
RenderedImages renderObjectIntoImages(const StrechaSet& set, const PlanarObject& object,
                                      const std::vector<std::string>& images, const std::string& out_dir);

}  // namespace volchange::strecha
