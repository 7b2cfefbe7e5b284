#include <volchange/registration/bundle_adjustment.h>

#include "images/reprojection_cost.h"
#include "images/solver_log.h"

#include <volchange/registration/intrinsics_precision.h>

#include <ceres/ceres.h>

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

namespace volchange::registration {

bool BundleAdjustmentOptions::IsValid(std::string* error) const {
  if (!(loss_scale_px > 0.0)) {
    *error = "loss_scale_px must be positive";
    return false;
  }
  if (!(calibration_significance >= 0.0 && calibration_significance < 1.0)) {
    *error = "calibration_significance must be in [0, 1)";
    return false;
  }
  if (!(function_tolerance >= 0.0)) {
    *error = "function_tolerance must not be negative";
    return false;
  }
  if (max_iterations < 1 || num_threads < 1) {
    *error = "max_iterations and num_threads must be at least 1";
    return false;
  }
  return true;
}

std::string BundleAdjustmentSummary::BriefReport() const {
  std::ostringstream s;
  s << "bundle adjustment: " << images << " images (+" << fixed_images << " fixed), " << points << " points, "
    << observations << " observations, RMSE " << initial_rmse_px << " -> " << final_rmse_px << " px, "
    << seconds << " s" << (failed ? " (failed: block restored)" : converged ? "" : " (not converged)");
  if (linear_solver_failures > 0) s << ", " << linear_solver_failures << " linear solver failures";
  return s.str();
}

std::string BundleAdjustmentSummary::FullReport() const {
  std::string s = BriefReport() + "\n" + calibration_report;
  if (solver_message_count > 0) {
    s += "Ceres logged " + std::to_string(solver_message_count) + " messages";
    s += solver_message_count > static_cast<int>(solver_messages.size()) ? ", the first:\n" : ":\n";
    for (const auto& m : solver_messages) s += "  " + m + "\n";
  }
  return s + solver_report;
}

namespace {

std::vector<int> heldIntrinsics(const BundleAdjustmentOptions& o) {
  std::vector<int> held;
  if (!o.refine_focal) held.push_back(CameraIntrinsics::kFocal);
  if (!o.refine_principal_point) {
    held.push_back(CameraIntrinsics::kCx);
    held.push_back(CameraIntrinsics::kCy);
  }
  if (!o.refine_radial) {
    held.push_back(CameraIntrinsics::kK1);
    held.push_back(CameraIntrinsics::kK2);
  }
  if (!o.refine_k3) held.push_back(CameraIntrinsics::kK3);
  if (!o.refine_tangential) {
    held.push_back(CameraIntrinsics::kP1);
    held.push_back(CameraIntrinsics::kP2);
  }
  return held;
}

// The tested parameters' values when held: the calibrated principal point (the image centre without
// one), no distortion.
double heldValue(const BlockCamera& camera, int param) {
  const CameraIntrinsics& c = camera.intrinsics;
  const auto& pp = camera.principal_point_prior;
  if (param == CameraIntrinsics::kCx) return pp ? pp->x() : 0.5 * (c.width - 1);
  if (param == CameraIntrinsics::kCy) return pp ? pp->y() : 0.5 * (c.height - 1);
  return 0.0;
}

// P(chi-square with \p dof degrees of freedom > m), in closed form (the odd case through erfc).
double chiSquareSurvival(double m, int dof) {
  double term, sum;
  if (dof % 2 == 0) {
    term = sum = std::exp(-0.5 * m);
    for (int j = 1; j < dof / 2; ++j) sum += (term *= 0.5 * m / j);
    return sum;
  }
  sum = std::erfc(std::sqrt(0.5 * m));
  term = std::sqrt(2.0 * m / M_PI) * std::exp(-0.5 * m);
  for (int j = 1; j <= dof / 2; ++j) {
    sum += term;
    term *= m / (2 * j + 1);
  }
  return sum;
}

struct Layout {
  std::vector<int> points;
  std::vector<char> camera_used, image_used;
  std::vector<int> free_images_of_camera;
};

ceres::Solver::Summary solve(ImageBlock& block, const BundleAdjustmentOptions& options, const Layout& layout,
                             const std::vector<std::vector<int>>& held_of_camera) {
  // One loss shared by every residual, owned here and declared before the problem that uses it (none:
  // plain squares).
  using Loss = BundleAdjustmentOptions::Loss;
  std::unique_ptr<ceres::LossFunction> loss_owner;
  if (options.loss == Loss::Huber) loss_owner = std::make_unique<ceres::HuberLoss>(options.loss_scale_px);
  if (options.loss == Loss::SoftL1) loss_owner = std::make_unique<ceres::SoftLOneLoss>(options.loss_scale_px);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  for (int p : layout.points)
    for (const auto& o : block.points[p].observations) {
      BlockImage& im = block.images[o.image];
      if (!im.registered) continue;
      problem.AddResidualBlock(ReprojectionCost::create(block.measured(o)), loss_owner.get(), im.pose.params.data(),
                               block.cameras[im.camera].intrinsics.params.data(), block.points[p].position.data());
    }
  bool gauge_held = false;
  for (std::size_t i = 0; i < block.images.size(); ++i) gauge_held |= layout.image_used[i] && block.images[i].fixed;
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    if (!layout.image_used[i] || !(block.images[i].fixed || !gauge_held)) continue;
    problem.SetParameterBlockConstant(block.images[i].pose.params.data());
    gauge_held = true;
  }
  for (std::size_t c = 0; c < block.cameras.size(); ++c) {
    if (!layout.camera_used[c]) continue;
    const std::vector<int>& held = held_of_camera[c];
    double* params = block.cameras[c].intrinsics.params.data();
    if (block.cameras[c].fixed || !options.refine_intrinsics || held.size() == CameraIntrinsics::kNumParams) {
      problem.SetParameterBlockConstant(params);
    } else if (!held.empty()) {
      problem.SetManifold(params, new ceres::SubsetManifold(CameraIntrinsics::kNumParams, held));
    }
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = options.num_threads;
  solver.function_tolerance = options.function_tolerance;
  solver.parameter_tolerance = 1e-9;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return summary;
}

// Tests each self-calibrated camera's radial distortion, principal point and p1 p2, one group at a time
// (see BundleAdjustmentOptions::calibration_significance); a group not significant is put back and added
// to the held parameters. Returns whether any was.
bool holdInsignificantCalibration(ImageBlock& block, const BundleAdjustmentOptions& options, const Layout& layout,
                                  std::vector<std::vector<int>>* held_of_camera, std::string* report) {
  const std::vector<int> held_by_options = heldIntrinsics(options);
  auto refinedByOptions = [&](int k) { return std::find(held_by_options.begin(), held_by_options.end(), k) == held_by_options.end(); };
  std::vector<int> refined;
  for (int k = 0; k < CameraIntrinsics::kNumParams; ++k)
    if (refinedByOptions(k)) refined.push_back(k);
  std::vector<std::pair<const char*, std::vector<int>>> groups;
  using I = CameraIntrinsics;
  if (refinedByOptions(I::kK1))
    groups.push_back({refinedByOptions(I::kK3) ? "k1 k2 k3" : "k1 k2",
                      refinedByOptions(I::kK3) ? std::vector<int>{I::kK1, I::kK2, I::kK3} : std::vector<int>{I::kK1, I::kK2}});
  if (refinedByOptions(I::kCx)) groups.push_back({"principal point", {I::kCx, I::kCy}});
  if (refinedByOptions(I::kP1)) groups.push_back({"p1 p2", {I::kP1, I::kP2}});
  if (groups.empty()) return false;
  const std::vector<IntrinsicsPrecision> precision = intrinsicsPrecision(
      // Huber's weights stand for soft-L1's (alike to the scale, both downweighting beyond it).
      block, refined,
      options.loss == BundleAdjustmentOptions::Loss::Squared ? std::numeric_limits<double>::infinity() : options.loss_scale_px);
  bool any = false;
  std::ostringstream s;
  for (std::size_t c = 0; c < block.cameras.size(); ++c) {
    if (!layout.camera_used[c] || block.cameras[c].fixed) continue;
    CameraIntrinsics& cam = block.cameras[c].intrinsics;
    s << "camera " << c << " (" << layout.free_images_of_camera[c] << " free images): focal " << cam.focal() << " (sigma "
      << precision[c].sigma(CameraIntrinsics::kFocal) << ");";
    for (const auto& [label, group] : groups) {
      const int m = static_cast<int>(group.size());
      Eigen::VectorXd shift(m);
      for (int k = 0; k < m; ++k) shift(k) = cam.params[group[k]] - heldValue(block.cameras[c], group[k]);
      double p_value = 1.0;
      if (precision[c].valid) {
        const Eigen::MatrixXd cov = precision[c].subCovariance(group);
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(cov);
        if (ldlt.info() == Eigen::Success && ldlt.isPositive() && cov.determinant() > 0.0)
          p_value = chiSquareSurvival(shift.dot(ldlt.solve(shift)), m);
      }
      const bool keep = p_value < options.calibration_significance;
      s << " " << label;
      for (int k = 0; k < m; ++k) s << " " << shift(k);
      s << " (sigma";
      for (int k = 0; k < m; ++k) s << " " << precision[c].sigma(group[k]);
      s << ", p " << p_value << (keep ? ", kept);" : ", held);");
      if (keep) continue;
      any = true;
      auto& held = (*held_of_camera)[c];
      for (int k : group) {
        cam.params[k] = heldValue(block.cameras[c], k);
        held.push_back(k);
      }
      std::sort(held.begin(), held.end());
    }
    s << "\n";
  }
  *report += s.str();
  return any;
}

}  // namespace

BundleAdjustmentSummary adjustBundle(ImageBlock& block, const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  Layout layout;
  layout.points = block.adjustablePoints();
  layout.camera_used.assign(block.cameras.size(), 0);
  layout.image_used.assign(block.images.size(), 0);
  layout.free_images_of_camera.assign(block.cameras.size(), 0);
  for (int p : layout.points)
    for (const auto& o : block.points[p].observations) {
      if (!block.images[o.image].registered) continue;
      layout.camera_used[block.images[o.image].camera] = 1;
      layout.image_used[o.image] = 1;
      ++summary.observations;
    }
  summary.points = static_cast<int>(layout.points.size());
  if (summary.observations == 0) return summary;
  bool any_fixed = false;
  for (std::size_t i = 0; i < block.images.size(); ++i) any_fixed |= layout.image_used[i] && block.images[i].fixed;
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    if (!layout.image_used[i]) continue;
    if (block.images[i].fixed) ++summary.fixed_images;
    else ++layout.free_images_of_camera[block.images[i].camera];
  }
  summary.images = std::accumulate(layout.free_images_of_camera.begin(), layout.free_images_of_camera.end(), 0);
  if (!any_fixed) {  // the gauge image
    --summary.images;
    ++summary.fixed_images;
  }
  summary.initial_rmse_px = block.reprojectionRmse();
  // What a failed solve puts back.
  std::vector<CameraPose> poses;
  std::vector<BlockCamera> cameras = block.cameras;
  std::vector<Eigen::Vector3d> positions;
  for (const auto& im : block.images) poses.push_back(im.pose);
  for (int p : layout.points) positions.push_back(block.points[p].position);
  std::vector<std::vector<int>> held_of_camera(block.cameras.size(), heldIntrinsics(options));
  const SolverLogCapture log;
  ceres::Solver::Summary ceres_summary = solve(block, options, layout, held_of_camera);
  if (ceres_summary.IsSolutionUsable() && options.refine_intrinsics && options.calibration_significance > 0.0 &&
      holdInsignificantCalibration(block, options, layout, &held_of_camera, &summary.calibration_report))
    ceres_summary = solve(block, options, layout, held_of_camera);
  summary.failed = !ceres_summary.IsSolutionUsable() || !std::isfinite(ceres_summary.final_cost);
  if (summary.failed) {
    for (std::size_t i = 0; i < poses.size(); ++i) block.images[i].pose = poses[i];
    block.cameras = cameras;
    for (std::size_t k = 0; k < positions.size(); ++k) block.points[layout.points[k]].position = positions[k];
  }
  summary.solver_message_count = static_cast<int>(log.messages().size());
  for (const auto& m : log.messages()) {
    summary.linear_solver_failures += m.find("Linear solver failure") != std::string::npos ? 1 : 0;
    if (static_cast<int>(summary.solver_messages.size()) < BundleAdjustmentSummary::kMaxSolverMessages)
      summary.solver_messages.push_back(m);
  }
  summary.final_rmse_px = block.reprojectionRmse();
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.solver_report = ceres_summary.FullReport();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volchange::registration

