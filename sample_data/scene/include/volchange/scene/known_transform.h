#pragma once
/// \file
/// A known rigid or similarity transform to displace a survey date on purpose, so that an alignment
/// method can be scored against the exact truth ("date displaced by up to 15 m and rotated by up to
/// 5 degrees about all three axes").
///
/// \code
///   auto series = volchange::scene::generateDemolitionSeries();
///   auto& moved = series.dates[1].cloud;
///   const auto truth = volchange::scene::randomDisplacement(7, 15.0, 5.0, 0.0, moved.bounds());
///   volchange::scene::applyTransform(truth, moved);         // moved = truth(original), shift kept
///   // ... align moved back onto series.dates[0].cloud, then compare with truth.inverse() ...
/// \endcode

#include <volchange/common/point_cloud.h>

#include <cstdint>

namespace volchange::scene {

/// x' = pivot + scale * rotation * (x - pivot) + translation, on global coordinates. The pivot keeps
/// the numbers small and the rotation meaningful (a rotation about the UTM origin would also move
/// the site by kilometres).
struct SimilarityTransform {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();  ///< global

  Eigen::Vector3d apply(const Eigen::Vector3d& global) const {
    return pivot + scale * (rotation * (global - pivot)) + translation;
  }
  SimilarityTransform inverse() const;
  /// The same transform as a 4x4 homogeneous matrix on global coordinates.
  Eigen::Matrix4d matrix() const;
  /// Rotation angle in degrees (axis-angle).
  double rotationDegrees() const;
};

/// A transform with a translation of length in [0.5, 1] * \p max_translation_m in a random direction, a
/// rotation of Z-Y-X angles each of magnitude in [0.5, 1] * \p max_rotation_deg with random signs, and a
/// scale in 1 +- [0.5, 1] * \p max_scale_change (0: rigid), about the centre of \p bounds.
SimilarityTransform randomDisplacement(std::uint32_t seed, double max_translation_m, double max_rotation_deg,
                                       double max_scale_change, const Bounds& bounds);

/// Applies \p t to every point of \p cloud in double and stores the result against the cloud's own
/// shift (unchanged), fields untouched.
void applyTransform(const SimilarityTransform& t, PointCloud& cloud);

}  // namespace volchange::scene
