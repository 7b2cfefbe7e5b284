#include <volchange/registration/bundle_adjustment.h>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <sstream>

namespace volchange::registration {

bool BundleAdjustmentOptions::IsValid(std::string* error) const {
  if (!(loss_scale_px > 0.0)) {
    *error = "loss_scale_px must be positive";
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
    << seconds << " s" << (converged ? "" : " (not converged)");
  return s.str();
}

std::string BundleAdjustmentSummary::FullReport() const { return BriefReport() + "\n" + solver_report; }

namespace {

struct ReprojectionCost {
  explicit ReprojectionCost(const Eigen::Vector2d& m) : measured(m) {}
  template <typename T>
  bool operator()(const T* pose, const T* intrinsics, const T* point, T* residual) const {
    T x_cam[3];
    ceres::AngleAxisRotatePoint(pose, point, x_cam);
    x_cam[0] += pose[3];
    x_cam[1] += pose[4];
    x_cam[2] += pose[5];
    if (x_cam[2] <= T(1e-9)) x_cam[2] = T(1e-9);  // a point swinging behind the camera: keep it finite
    T uv[2];
    distortAndProject(intrinsics, x_cam, uv);
    residual[0] = uv[0] - T(measured.x());
    residual[1] = uv[1] - T(measured.y());
    return true;
  }
  Eigen::Vector2d measured;
};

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

}  // namespace

BundleAdjustmentSummary adjustBundle(ImageBlock& block, const BundleAdjustmentOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BundleAdjustmentSummary summary;
  // One loss shared by every residual, owned here and declared before the problem that uses it.
  const auto loss_owner = std::make_unique<ceres::HuberLoss>(options.loss_scale_px);
  ceres::LossFunction* loss = loss_owner.get();
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);

  const std::vector<int> points = block.adjustablePoints();
  std::vector<char> camera_used(block.cameras.size(), 0), image_used(block.images.size(), 0);
  for (int p : points) {
    for (const auto& o : block.points[p].observations) {
      BlockImage& im = block.images[o.image];
      if (!im.registered) continue;
      auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6, CameraIntrinsics::kNumParams, 3>(
          new ReprojectionCost(block.measured(o)));
      problem.AddResidualBlock(cost, loss, im.pose.params.data(), block.cameras[im.camera].intrinsics.params.data(),
                               block.points[p].position.data());
      camera_used[im.camera] = 1;
      image_used[o.image] = 1;
      ++summary.observations;
    }
  }
  summary.points = static_cast<int>(points.size());
  if (summary.observations == 0) return summary;
  summary.initial_rmse_px = block.reprojectionRmse();
  bool any_fixed = false;
  for (std::size_t i = 0; i < block.images.size(); ++i) any_fixed |= image_used[i] && block.images[i].fixed;
  bool gauge_held = any_fixed;
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    if (!image_used[i]) continue;
    if (block.images[i].fixed || !gauge_held) {
      problem.SetParameterBlockConstant(block.images[i].pose.params.data());
      gauge_held = true;
      ++summary.fixed_images;
    } else {
      ++summary.images;
    }
  }
  std::vector<int> free_images_of_camera(block.cameras.size(), 0);
  for (std::size_t i = 0; i < block.images.size(); ++i)
    if (image_used[i] && !block.images[i].fixed) ++free_images_of_camera[block.images[i].camera];
  for (std::size_t c = 0; c < block.cameras.size(); ++c) {
    if (!camera_used[c]) continue;
    std::vector<int> held = heldIntrinsics(options);
    if (free_images_of_camera[c] < options.min_images_for_principal_point) {
      for (int k : {CameraIntrinsics::kCx, CameraIntrinsics::kCy, CameraIntrinsics::kP1, CameraIntrinsics::kP2})
        if (std::find(held.begin(), held.end(), k) == held.end()) held.push_back(k);
      std::sort(held.begin(), held.end());
    }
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
  solver.function_tolerance = 1e-6;
  solver.parameter_tolerance = 1e-9;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver, &problem, &ceres_summary);
  summary.final_rmse_px = block.reprojectionRmse();
  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.solver_report = ceres_summary.FullReport();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volchange::registration
