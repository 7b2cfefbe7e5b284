#pragma once
// Planes fitted to small neighbourhoods: the normals the coarse features and the fine fit use, and the
// per-point planes the accuracy report measures against.

#include "clouds/point_search.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace volchange::registration::detail {

struct LocalPlane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// Surface variation lambda_min / (lambda_0 + lambda_1 + lambda_2): 0 on a perfect plane, 1/3 for
  /// isotropic scatter (vegetation, noise).
  double variation = 1.0;
  bool valid = false;  ///< at least three neighbours not all on one line
  /// The fitted points' mean squared distance from the plane (m^2): noise and any misfit (an edge, a
  /// step, curvature) alike.
  double misfit = 0.0;
  /// How uncertain the plane is at q: the variance of its offset along the normal there (m^2), the
  /// centroid's share misfit / n plus the tilt's, which grows with the distance from the centroid along
  /// each in-plane axis as misfit / (that axis' scatter). Zero for an invalid plane.
  double offsetVariance(const Eigen::Vector3d& q) const {
    return valid ? misfit / count + (q - centroid).dot(tilt * (q - centroid)) : 0.0;
  }
  double count = 0.0;                              ///< points fitted
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Zero();  ///< misfit * sum over in-plane axes e e^T / scatter
};

/// Least-squares plane (PCA, in double, about the centroid) through points[indices].
LocalPlane fitPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices);

struct LocalPlanes {
  std::vector<Eigen::Vector3f> normals;
  std::vector<float> variation;  ///< see LocalPlane::variation; 1 where no plane could be fitted
};

/// A plane through the \p k nearest neighbours of every point, normals turned towards \p viewpoint so
/// that both dates orient a surface alike (features depend on the sign). On \p threads threads (0: all
/// cores; the same whatever the number).
LocalPlanes fitLocalPlanes(const std::vector<Eigen::Vector3f>& points, const PointSearch& search, int k,
                           const Eigen::Vector3f& viewpoint, int threads = 0);

/// How well point-to-plane residuals on these (point, normal) pairs pin down a rigid motion: the ratio
/// of the weakest to the strongest eigenvalue of the 6x6 information matrix, with rotations scaled by
/// the cloud's radius so that both blocks are in metres. Near 0 means a direction the surfaces cannot
/// see (a single plane: sliding along it; a cylinder: turning about its axis).
struct ConstraintStrength {
  double ratio = 0.0;
  Eigen::Matrix<double, 6, 1> weakest = Eigen::Matrix<double, 6, 1>::Zero();  ///< (rotation, translation)
  /// Human-readable name of the weakest direction, e.g. "translation along (0.71, 0.71, 0.00)".
  std::string describe() const;
  /// Standard deviation of (roll, pitch, yaw) in radians and (x, y, z) in metres about the points'
  /// centroid that residuals of scale \p sigma leave (sigma^2 times the inverse information); infinite
  /// along a motion the surfaces do not see at all.
  Eigen::Matrix<double, 6, 1> predictedDeviation(double sigma) const;
  /// The same as text: "x 3.1 mm, y 2.9 mm, z 0.2 mm, roll 0.0010, pitch 0.0011, yaw 0.0520 deg".
  std::string describePredictedDeviation(double sigma) const;

  /// sigma^2 times the inverse information: (roll, pitch, yaw) in radians, (x, y, z) in m, about centre.
  Eigen::Matrix<double, 6, 6> covariance(double sigma) const;

  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the points' weighted centroid
  double radius = 0.0;  ///< RMS distance of the points from their centroid: the rotations' scale, m
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();  ///< ascending, radius-scaled
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Zero();
};
ConstraintStrength constraintStrength(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals,
                                      const std::vector<double>& weights);

}  // namespace volchange::registration::detail
