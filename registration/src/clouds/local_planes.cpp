#include "clouds/local_planes.h"

#include <volchange/common/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <string>

namespace volchange::registration::detail {

LocalPlane fitPlane(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& indices) {
  LocalPlane plane;
  if (indices.size() < 3) return plane;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : indices) c += points[i].cast<double>();
  c /= double(indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : indices) {
    const Eigen::Vector3d d = points[i].cast<double>() - c;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d l = eig.eigenvalues().cwiseMax(0.0);
  const double sum = l.sum();
  plane.centroid = c;
  // A line (second eigenvalue ~ 0) has no plane.
  if (!(sum > 0.0) || l(1) <= 1e-12 * sum) return plane;
  plane.normal = eig.eigenvectors().col(0);
  plane.variation = l(0) / sum;
  plane.valid = true;
  plane.count = double(indices.size());
  plane.misfit = l(0) / plane.count;
  for (int k = 1; k < 3; ++k)
    plane.tilt += (plane.misfit / l(k)) * eig.eigenvectors().col(k) * eig.eigenvectors().col(k).transpose();
  return plane;
}

LocalPlanes fitLocalPlanes(const std::vector<Eigen::Vector3f>& points, const PointSearch& search, int k,
                           const Eigen::Vector3f& viewpoint, int threads) {
  LocalPlanes out;
  out.normals.assign(points.size(), Eigen::Vector3f::UnitZ());
  out.variation.assign(points.size(), 1.0f);
  parallelForEach(points.size(), 512, threads, [&](std::size_t i) {
    std::vector<int> idx;
    std::vector<float> sq;
    search.nearestK(points[i], k, idx, sq);
    const LocalPlane plane = fitPlane(points, idx);
    if (!plane.valid) return;
    Eigen::Vector3f n = plane.normal.cast<float>();
    if (n.dot(viewpoint - points[i]) < 0.0f) n = -n;
    out.normals[i] = n;
    out.variation[i] = float(plane.variation);
  });
  return out;
}

std::string ConstraintStrength::describe() const {
  const bool rotation = weakest.head<3>().norm() > weakest.tail<3>().norm();
  const Eigen::Vector3d d = (rotation ? weakest.head<3>() : weakest.tail<3>()).normalized();
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s (%.2f, %.2f, %.2f)", rotation ? "rotation about" : "translation along",
                d.x(), d.y(), d.z());
  return buf;
}

ConstraintStrength constraintStrength(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<Eigen::Vector3f>& normals,
                                      const std::vector<double>& weights) {
  ConstraintStrength s;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    c += weights[i] * points[i].cast<double>();
    wsum += weights[i];
  }
  if (wsum <= 0.0) return s;
  c /= wsum;
  double r2 = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) r2 += weights[i] * (points[i].cast<double>() - c).squaredNorm();
  const double radius = std::sqrt(r2 / wsum);
  if (!(radius > 0.0)) return s;
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (weights[i] <= 0.0) continue;
    const Eigen::Vector3d n = normals[i].cast<double>();
    Eigen::Matrix<double, 6, 1> j;
    j.head<3>() = ((points[i].cast<double>() - c) / radius).cross(n);
    j.tail<3>() = n;
    h += weights[i] * j * j.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(h);
  const double top = eig.eigenvalues()(5);
  if (!(top > 0.0)) return s;
  s.ratio = std::max(0.0, eig.eigenvalues()(0)) / top;
  s.weakest = eig.eigenvectors().col(0);
  s.radius = radius;
  s.centre = c;
  s.eigenvalues = eig.eigenvalues();
  s.eigenvectors = eig.eigenvectors();
  return s;
}

Eigen::Matrix<double, 6, 1> ConstraintStrength::predictedDeviation(double sigma) const {
  Eigen::Matrix<double, 6, 1> variance = Eigen::Matrix<double, 6, 1>::Zero();
  const double top = eigenvalues(5);
  for (int j = 0; j < 6; ++j) {
    // Rounding leaves a blind motion a tiny eigenvalue rather than none.
    const double inverse = eigenvalues(j) > 1e-12 * top ? 1.0 / eigenvalues(j) : HUGE_VAL;
    for (int k = 0; k < 6; ++k) {
      const double share = eigenvectors(k, j) * eigenvectors(k, j);
      if (share > 0.0) variance(k) += share * inverse;
    }
  }
  if (!(top > 0.0)) variance.setConstant(HUGE_VAL);
  Eigen::Matrix<double, 6, 1> deviation = sigma * variance.cwiseSqrt();
  deviation.head<3>() /= radius;  // the information was on rotations scaled by the radius
  return deviation;
}

Eigen::Matrix<double, 6, 6> ConstraintStrength::covariance(double sigma) const {
  const double top = eigenvalues(5);
  Eigen::Matrix<double, 6, 6> c = Eigen::Matrix<double, 6, 6>::Zero();
  if (!(top > 0.0)) return Eigen::Matrix<double, 6, 6>::Identity() * 1e30;
  for (int j = 0; j < 6; ++j) {
    // A blind motion: huge but finite, so that the products below stay numbers.
    const double inverse = eigenvalues(j) > 1e-12 * top ? 1.0 / eigenvalues(j) : 1e30;
    c += inverse * eigenvectors.col(j) * eigenvectors.col(j).transpose();
  }
  // Back from rotations scaled by the radius.
  c.topRows<3>() /= radius;
  c.leftCols<3>() /= radius;
  return sigma * sigma * c;
}

std::string ConstraintStrength::describePredictedDeviation(double sigma) const {
  const Eigen::Matrix<double, 6, 1> d = predictedDeviation(sigma);
  char buf[160];
  std::snprintf(buf, sizeof buf, "x %.1f mm, y %.1f mm, z %.1f mm, roll %.4f, pitch %.4f, yaw %.4f deg", 1e3 * d(3),
                1e3 * d(4), 1e3 * d(5), d(0) * 180.0 / M_PI, d(1) * 180.0 / M_PI, d(2) * 180.0 / M_PI);
  return buf;
}

}  // namespace volchange::registration::detail
