#pragma once
// The best-fitting plane of a few tens of points from their first and second moments, in closed form.
// Eigen's iterative SelfAdjointEigenSolver::compute took about a third of every neighbourhood fit of
// the detector; computeDirect (the roots of the characteristic cubic, then the kernel of A - lambda I)
// takes a fraction of it. Eigen documents a worst relative error of 1e-8 on the eigenvalues in double,
// relative to the largest: far below a plane's smallest spread (the noise, a few hundredths of the
// largest). The normal is the kernel of the best separated eigenvalue, so it stays accurate on the
// usual plane (two large eigenvalues close together, one small); only when the two smallest are
// nearly equal (a line of points: no plane) does it become arbitrary, as the plane itself is.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <cstddef>

namespace volchange::detail {

/// Sums of the offsets of points from an origin and of their products: a mean and a covariance in one
/// pass. Offsets from a point near the points keep the sums well conditioned (no large coordinates
/// cancelling in the covariance).
struct PointMoments {
  std::size_t n = 0;
  double sx = 0.0, sy = 0.0, sz = 0.0;
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;

  void add(double x, double y, double z) {
    sx += x, sy += y, sz += z;
    xx += x * x, xy += x * y, xz += x * z, yy += y * y, yz += y * z, zz += z * z;
    ++n;
  }
  /// The mean offset; n must not be 0.
  Eigen::Vector3d mean() const { return Eigen::Vector3d(sx, sy, sz) / static_cast<double>(n); }
  /// The covariance of the points (divided by n); n must not be 0.
  Eigen::Matrix3d covariance() const {
    const Eigen::Vector3d m = mean();
    Eigen::Matrix3d c;
    c << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return c / static_cast<double>(n) - m * m.transpose();
  }
};

struct PlaneFromMoments {
  Eigen::Vector3d spread;  ///< eigenvalues of the covariance, ascending, m^2
  Eigen::Vector3d normal;  ///< unit eigenvector of the smallest: the plane's normal (its sign arbitrary)
};

/// The plane of a symmetric 3x3 covariance matrix.
inline PlaneFromMoments planeFromCovariance(const Eigen::Matrix3d& covariance) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(covariance);
  return {eigen.eigenvalues(), eigen.eigenvectors().col(0)};
}

}  // namespace volchange::detail
