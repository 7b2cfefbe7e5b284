#pragma once
/// \file
/// A rigid or similarity map x' = scale * R * x + t, held in double, as every alignment stage reports it.

#include <Eigen/Core>

#include <string>

namespace volchange::registration {

/// Which maps an alignment may return. Rigid for dates georeferenced alike; Similarity when the dates
/// come from separate photogrammetric blocks whose scale is only as good as their GPS (a 0.1-1 % scale
/// error is common there), at the price of one more unknown to pin down.
enum class TransformModel { Rigid, Similarity };

/// "rigid" or "similarity".
const char* transformModelName(TransformModel model);
/// Parses "rigid" / "similarity"; throws volchange::Error naming the text otherwise.
TransformModel parseTransformModel(const std::string& text);

/// x' = scale * rotation * x + translation. Kept as its parts rather than a 4x4 so that the rotation
/// stays orthonormal through compositions and the scale is read directly.
struct SimilarityTransform {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return scale * (rotation * x) + translation; }

  /// The map "this after \p first".
  SimilarityTransform operator*(const SimilarityTransform& first) const;
  SimilarityTransform inverse() const;

  /// The homogeneous 4x4 matrix [sR t; 0 1].
  Eigen::Matrix4d matrix() const;
  /// Splits a 4x4 similarity matrix; throws volchange::Error when the 3x3 block is not a positive
  /// multiple of a rotation (to 1e-6) or the last row is not (0 0 0 1).
  static SimilarityTransform fromMatrix(const Eigen::Matrix4d& m);

  /// The same map for coordinates held relative to origins: if y = T(x) then
  /// (y - out_origin) = T.rebased(in_origin, out_origin)(x - in_origin). This is how a map between
  /// UTM-sized global coordinates is carried into a cloud's local (shifted) frame without losing digits.
  SimilarityTransform rebased(const Eigen::Vector3d& in_origin, const Eigen::Vector3d& out_origin) const;

  /// Angle of the rotation about its own axis, degrees in [0, 180].
  double rotationAngleDegrees() const;
  /// (roll, pitch, yaw) in degrees with rotation = Rz(yaw) * Ry(pitch) * Rx(roll), the photogrammetric
  /// omega-phi-kappa order most survey software prints.
  Eigen::Vector3d eulerAnglesDegrees() const;
  /// Rz(yaw) * Ry(pitch) * Rx(roll) from degrees, the inverse of eulerAnglesDegrees().
  static Eigen::Matrix3d rotationFromEulerDegrees(double roll, double pitch, double yaw);
};

}  // namespace volchange::registration
