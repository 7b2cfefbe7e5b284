#include <volchange/registration/intrinsics_precision.h>

#include "images/reprojection_cost.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

namespace volchange::registration {

double IntrinsicsPrecision::sigma(int param) const {
  if (!valid) return -1.0;
  const auto it = std::find(parameters.begin(), parameters.end(), param);
  if (it == parameters.end()) return -1.0;
  const auto k = it - parameters.begin();
  return std::sqrt(std::max(0.0, covariance(k, k)));
}

Eigen::MatrixXd IntrinsicsPrecision::subCovariance(const std::vector<int>& params) const {
  std::vector<Eigen::Index> at;
  for (int p : params) at.push_back(std::find(parameters.begin(), parameters.end(), p) - parameters.begin());
  Eigen::MatrixXd out(at.size(), at.size());
  for (std::size_t a = 0; a < at.size(); ++a)
    for (std::size_t b = 0; b < at.size(); ++b) out(a, b) = covariance(at[a], at[b]);
  return out;
}

namespace {

// One observation's weighted Jacobian with respect to the reduced unknowns (free pose, free intrinsics)
// and to its tie point.
// Fixed-capacity matrices: a tie point has thousands of siblings, and heap allocations would cost more
// than the arithmetic.
constexpr int kMaxColumns = 6 + CameraIntrinsics::kNumParams;
using ObservationJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMaxColumns>;
using CouplingBlock = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxColumns, 3>;

struct LinearisedObservation {
  int columns = 0;
  std::array<int, kMaxColumns> index{};  // columns of the reduced system
  ObservationJacobian J;
  Eigen::Matrix<double, 2, 3> Jp;
};

}  // namespace

std::vector<IntrinsicsPrecision> intrinsicsPrecision(const ImageBlock& block, const std::vector<int>& parameters,
                                                     double loss_scale_px) {
  std::vector<IntrinsicsPrecision> out(block.cameras.size());
  const std::vector<int> points = block.adjustablePoints();
  std::vector<char> image_used(block.images.size(), 0);
  for (int p : points)
    for (const auto& o : block.points[p].observations)
      if (block.images[o.image].registered) image_used[o.image] = 1;
  bool any_fixed = false;
  for (std::size_t i = 0; i < block.images.size(); ++i) any_fixed |= image_used[i] && block.images[i].fixed;
  // Unknowns: 6 per free pose, then the parameters of each free camera.
  std::vector<int> pose_at(block.images.size(), -1), camera_at(block.cameras.size(), -1);
  int n = 0;
  for (std::size_t i = 0; i < block.images.size(); ++i)
    if (image_used[i] && !block.images[i].fixed) {
      pose_at[i] = n;
      n += 6;
      if (!block.cameras[block.images[i].camera].fixed) camera_at[block.images[i].camera] = 0;
    }
  const int poses_end = n;
  for (std::size_t c = 0; c < block.cameras.size(); ++c)
    if (camera_at[c] == 0) {
      camera_at[c] = n;
      n += static_cast<int>(parameters.size());
    }
  if (n == poses_end) return out;

  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  double weighted_squares = 0.0;
  long observations = 0;
  std::vector<LinearisedObservation> lin;
  std::vector<CouplingBlock> B, CinvBt;
  for (int p : points) {
    const TiePoint& tp = block.points[p];
    lin.clear();
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (const auto& o : tp.observations) {
      const BlockImage& im = block.images[o.image];
      if (!im.registered) continue;
      const std::unique_ptr<ceres::CostFunction> cost(ReprojectionCost::create(block.measured(o)));
      const double* blocks[3] = {im.pose.params.data(), block.cameras[im.camera].intrinsics.params.data(),
                                 tp.position.data()};
      Eigen::Matrix<double, 2, 6, Eigen::RowMajor> Jpose;
      Eigen::Matrix<double, 2, CameraIntrinsics::kNumParams, Eigen::RowMajor> Jcam;
      Eigen::Matrix<double, 2, 3, Eigen::RowMajor> Jpoint;
      double* jacobians[3] = {Jpose.data(), Jcam.data(), Jpoint.data()};
      Eigen::Vector2d r;
      if (!cost->Evaluate(blocks, r.data(), jacobians) || !r.allFinite()) continue;
      // The Huber loss's weight at the solution (iteratively reweighted least squares).
      const double w = r.norm() <= loss_scale_px ? 1.0 : loss_scale_px / r.norm();
      weighted_squares += w * r.squaredNorm();
      ++observations;
      const double sw = std::sqrt(w);
      LinearisedObservation l;
      l.Jp = sw * Jpoint;
      C += l.Jp.transpose() * l.Jp;
      l.J.resize(2, (pose_at[o.image] >= 0 ? 6 : 0) + (camera_at[im.camera] >= 0 ? static_cast<int>(parameters.size()) : 0));
      if (pose_at[o.image] >= 0)
        for (int k = 0; k < 6; ++k) {
          l.index[l.columns] = pose_at[o.image] + k;
          l.J.col(l.columns++) = sw * Jpose.col(k);
        }
      if (camera_at[im.camera] >= 0)
        for (std::size_t k = 0; k < parameters.size(); ++k) {
          l.index[l.columns] = camera_at[im.camera] + static_cast<int>(k);
          l.J.col(l.columns++) = sw * Jcam.col(parameters[k]);
        }
      lin.push_back(l);
    }
    // Eliminating the point: S -= B C^-1 B^T over its observations' pairs.
    if (!(C.determinant() > 0.0)) continue;
    const Eigen::Matrix3d C_inv = C.inverse();
    CinvBt.resize(lin.size());
    B.resize(lin.size());
    for (std::size_t a = 0; a < lin.size(); ++a) {
      B[a] = lin[a].J.transpose() * lin[a].Jp;
      CinvBt[a] = B[a] * C_inv;
    }
    for (std::size_t a = 0; a < lin.size(); ++a) {
      const int na = lin[a].columns;
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxColumns, kMaxColumns> JtJ =
          lin[a].J.transpose() * lin[a].J;
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < na; ++j) S(lin[a].index[i], lin[a].index[j]) += JtJ(i, j);
      for (std::size_t b = 0; b < lin.size(); ++b) {
        const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxColumns, kMaxColumns> E =
            CinvBt[a] * B[b].transpose();
        for (int i = 0; i < na; ++i)
          for (int j = 0; j < lin[b].columns; ++j) S(lin[a].index[i], lin[b].index[j]) -= E(i, j);
      }
    }
  }
  // Equilibrated, so that radians, metres and pixels share one threshold; the free network's datum
  // (7 directions, none when images are fixed) is the near-null space the pseudo-inverse leaves out.
  Eigen::VectorXd d = S.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Se = d.asDiagonal() * S * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Se);
  if (eig.info() != Eigen::Success) return out;
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const int datum = any_fixed ? 0 : 7;
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(n);
  for (int k = datum; k < n; ++k)
    if (lambda(k) > 1e-12 * lambda(n - 1)) inv(k) = 1.0 / lambda(k);
  const int rank = static_cast<int>((inv.array() > 0.0).count());
  const Eigen::MatrixXd pinv = d.asDiagonal() * eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose() *
                               d.asDiagonal();
  const int redundancy = static_cast<int>(2 * observations - rank - 3 * static_cast<long>(points.size()));
  if (redundancy <= 0) return out;
  const double sigma0_sq = weighted_squares / redundancy;
  for (std::size_t c = 0; c < block.cameras.size(); ++c) {
    if (camera_at[c] < 0) continue;
    IntrinsicsPrecision& q = out[c];
    q.valid = true;
    q.parameters = parameters;
    const int m = static_cast<int>(parameters.size());
    q.covariance = sigma0_sq * pinv.block(camera_at[c], camera_at[c], m, m);
    q.sigma0_px = std::sqrt(sigma0_sq);
    q.redundancy = redundancy;
  }
  return out;
}

}  // namespace volchange::registration
