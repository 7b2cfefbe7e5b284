#include <volchange/registration/incremental_reconstruction.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace volchange::registration {

bool ReconstructionOptions::IsValid(std::string* error) const {
  if (min_pnp_inliers < 6) {
    *error = "min_pnp_inliers must be at least 6";
    return false;
  }
  if (!(pnp_threshold_px > 0.0 && max_error_px > 0.0 && final_max_error_px > 0.0)) {
    *error = "pixel thresholds must be positive";
    return false;
  }
  if (final_max_error_px > max_error_px) {
    *error = "final_max_error_px must not exceed max_error_px";
    return false;
  }
  return bundle.IsValid(error);
}

std::string ReconstructionSummary::BriefReport() const {
  std::ostringstream s;
  s << images_registered << " images registered";
  if (initial_pair_a >= 0) s << " from the initial pair " << initial_pair_a << "-" << initial_pair_b;
  if (anchor_points > 0) s << " from " << anchor_points << " tie points of the fixed images";
  s << ", " << observations_rejected << " observations rejected, " << adjustments << " adjustments, RMSE "
    << reprojection_rmse_px << " px";
  return s.str();
}

std::string ReconstructionSummary::FullReport() const {
  std::string s = BriefReport();
  for (const auto& step : steps) s += "\n    " + step;
  return s;
}

namespace {

cv::Mat cameraMatrix(const CameraIntrinsics& c) {
  return (cv::Mat_<double>(3, 3) << c.params[CameraIntrinsics::kFocal], 0, c.params[CameraIntrinsics::kCx], 0,
          c.params[CameraIntrinsics::kFocal], c.params[CameraIntrinsics::kCy], 0, 0, 1);
}

cv::Mat distortion(const CameraIntrinsics& c) {
  return (cv::Mat_<double>(5, 1) << c.params[CameraIntrinsics::kK1], c.params[CameraIntrinsics::kK2],
          c.params[CameraIntrinsics::kP1], c.params[CameraIntrinsics::kP2], c.params[CameraIntrinsics::kK3]);
}

void unregisterAll(ImageBlock& block) {
  for (auto& im : block.images)
    if (!im.fixed) im.registered = false;
  for (auto& p : block.points) p.triangulated = false;
}

double medianAngleDeg(const ImageBlock& block, int a, int b) {
  std::vector<double> angles;
  const Eigen::Vector3d ca = block.images[a].pose.centre(), cb = block.images[b].pose.centre();
  for (const auto& p : block.points) {
    if (!p.triangulated) continue;
    const Eigen::Vector3d ra = (p.position - ca).normalized(), rb = (p.position - cb).normalized();
    angles.push_back(std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)) * 180.0 / M_PI);
  }
  if (angles.empty()) return 0.0;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  return angles[angles.size() / 2];
}

// Relative pose of the pair from the essential matrix, the baseline scaled to the GPS distance so that the
// free network starts near metric scale.
bool tryInitialPair(ImageBlock& block, const VerifiedPair& pair, const ReconstructionOptions& options) {
  const int a = pair.image_a, b = pair.image_b;
  std::vector<cv::Point2d> na, nb;
  for (const auto& [fa, fb] : pair.matches) {
    const Eigen::Vector2d xa = block.intrinsicsOf(a).undistortToNormalized(block.measured({a, fa}));
    const Eigen::Vector2d xb = block.intrinsicsOf(b).undistortToNormalized(block.measured({b, fb}));
    na.emplace_back(xa.x(), xa.y());
    nb.emplace_back(xb.x(), xb.y());
  }
  const double threshold = options.max_error_px / block.intrinsicsOf(a).focal();
  cv::Mat mask;
  const cv::Mat E = cv::findEssentialMat(na, nb, 1.0, cv::Point2d(0, 0), cv::RANSAC, 0.9999, threshold, 2000, mask);
  if (E.rows != 3 || E.cols != 3) return false;
  cv::Mat R, t;
  if (cv::recoverPose(E, na, nb, R, t, 1.0, cv::Point2d(0, 0), mask) < options.min_initial_points) return false;
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(t, te);
  const auto& pa = block.images[a].prior;
  const auto& pb = block.images[b].prior;
  const double baseline = pa.valid && pb.valid && (pa.centre - pb.centre).norm() > 0.0 ? (pa.centre - pb.centre).norm() : 1.0;
  block.images[a].pose = CameraPose::fromRotationAndTranslation(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  block.images[b].pose = CameraPose::fromRotationAndTranslation(Re, te.normalized() * baseline);
  block.images[a].registered = block.images[b].registered = true;
  const int n = triangulateTracks(block, options.triangulation);
  if (n < options.min_initial_points || medianAngleDeg(block, a, b) < options.min_initial_angle_deg) {
    unregisterAll(block);
    return false;
  }
  return true;
}

bool initialise(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  std::vector<const VerifiedPair*> candidates;
  for (const auto& p : block.pairs) candidates.push_back(&p);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const VerifiedPair* x, const VerifiedPair* y) { return x->matches.size() > y->matches.size(); });
  const std::size_t tries = std::min<std::size_t>(candidates.size(), 30);
  for (std::size_t k = 0; k < tries; ++k) {
    if (tryInitialPair(block, *candidates[k], options)) {
      summary->initial_pair_a = candidates[k]->image_a;
      summary->initial_pair_b = candidates[k]->image_b;
      return true;
    }
  }
  return false;
}

void adjust(ImageBlock& block, const ReconstructionOptions& options, bool intrinsics, ReconstructionSummary* summary) {
  BundleAdjustmentOptions ba = options.bundle;
  ba.refine_intrinsics = intrinsics;
  // While the block grows, a rough optimum is enough: the next image and the final rounds refine it.
  ba.max_iterations = std::min(ba.max_iterations, intrinsics ? 50 : 25);
  summary->final_adjustment = adjustBundle(block, ba);
  ++summary->adjustments;
  const int removed = block.removeObservationsOver(options.max_error_px);
  summary->observations_rejected += removed;
  summary->steps.push_back(summary->final_adjustment.BriefReport() + ", " + std::to_string(removed) + " removed");
}

int freeRegistered(const ImageBlock& block) {
  int n = 0;
  for (const auto& im : block.images) n += im.registered && !im.fixed ? 1 : 0;
  return n;
}

// Registers every image it can, the best connected first; adjusts the block as it grows.
void growBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  std::vector<int> attempts(block.images.size(), 0);
  int at_last_adjustment = freeRegistered(block);
  const int total = static_cast<int>(block.images.size());
  for (;;) {
    std::vector<int> visible(block.images.size(), 0);
    for (const auto& p : block.points)
      if (p.triangulated)
        for (const auto& o : p.observations) ++visible[o.image];
    int best = -1;
    for (int i = 0; i < total; ++i) {
      const auto& im = block.images[i];
      if (im.registered || im.fixed || attempts[i] >= 2 || visible[i] < options.min_pnp_inliers) continue;
      if (best < 0 || visible[i] > visible[best]) best = i;
    }
    if (best < 0) break;
    const int inliers = registerImageByPnp(block, best, options);
    summary->steps.push_back("image " + std::to_string(best) + ": PnP " + std::to_string(inliers) + " inliers of " +
                             std::to_string(visible[best]));
    if (inliers == 0) {
      ++attempts[best];
      continue;
    }
    triangulateTracks(block, options.triangulation);
    const int n = freeRegistered(block);
    reportProgress(options.progress, "bundle adjustment", static_cast<double>(block.registeredCount()) / total);
    if (n <= 4 || n >= at_last_adjustment * 1.3) {
      // Focal length and radial distortion once enough images constrain them: an initial focal a few
      // percent off otherwise makes every new PnP pose worse than the last.
      adjust(block, options, n >= 6, summary);
      triangulateTracks(block, options.triangulation);
      at_last_adjustment = n;
    }
  }
}

}  // namespace

int estimatePoseByPnp(const ImageBlock& block, int image, const std::vector<Correspondence2d3d>& correspondences,
                      const ReconstructionOptions& options, CameraPose* pose) {
  if (static_cast<int>(correspondences.size()) < options.min_pnp_inliers) return 0;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> pixels;
  for (const auto& c : correspondences) {
    object.emplace_back(c.point.x(), c.point.y(), c.point.z());
    pixels.emplace_back(c.pixel.x(), c.pixel.y());
  }
  const CameraIntrinsics& cam = block.intrinsicsOf(image);
  const cv::Mat K = cameraMatrix(cam), dist = distortion(cam);
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  if (!cv::solvePnPRansac(object, pixels, K, dist, rvec, tvec, false, 2000, static_cast<float>(options.pnp_threshold_px),
                          0.9999, inliers, cv::SOLVEPNP_EPNP))
    return 0;
  if (static_cast<int>(inliers.size()) < options.min_pnp_inliers) return 0;
  std::vector<cv::Point3d> in_object;
  std::vector<cv::Point2d> in_pixels;
  for (int k : inliers) {
    in_object.push_back(object[k]);
    in_pixels.push_back(pixels[k]);
  }
  cv::solvePnPRefineLM(in_object, in_pixels, K, dist, rvec, tvec);
  for (int k = 0; k < 3; ++k) {
    pose->params[k] = rvec.at<double>(k);
    pose->params[3 + k] = tvec.at<double>(k);
  }
  return static_cast<int>(inliers.size());
}

int registerImageByPnp(ImageBlock& block, int image, const ReconstructionOptions& options,
                       const std::vector<char>& use_point) {
  std::vector<Correspondence2d3d> correspondences;
  for (std::size_t p = 0; p < block.points.size(); ++p) {
    const auto& tp = block.points[p];
    if (!tp.triangulated || (!use_point.empty() && !use_point[p])) continue;
    for (const auto& o : tp.observations)
      if (o.image == image) correspondences.push_back({tp.position, block.measured(o)});
  }
  BlockImage& im = block.images[image];
  const int inliers = estimatePoseByPnp(block, image, correspondences, options, &im.pose);
  if (inliers == 0) return 0;
  im.registered = true;
  im.note.clear();
  return inliers;
}

int refineBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  const int before = summary->observations_rejected;
  for (int round = 0; round < 2; ++round) {
    adjust(block, options, true, summary);
    triangulateTracks(block, options.triangulation);
  }
  // Repeated removal at the final threshold: each adjustment moves the block a little towards the
  // consistent tie points, which lets the next round see the inconsistent ones more clearly.
  for (int round = 0; round < 4; ++round) {
    BundleAdjustmentOptions ba = options.bundle;
    ba.refine_intrinsics = true;
    summary->final_adjustment = adjustBundle(block, ba);
    ++summary->adjustments;
    const int removed = block.removeObservationsOver(options.final_max_error_px);
    summary->observations_rejected += removed;
    summary->steps.push_back("final " + summary->final_adjustment.BriefReport() + ", " + std::to_string(removed) + " removed");
    if (removed == 0) break;
  }
  summary->reprojection_rmse_px = block.reprojectionRmse();
  return summary->observations_rejected - before;
}

ReconstructionSummary reconstructIncrementally(ImageBlock& block, const ReconstructionOptions& options) {
  ReconstructionSummary summary;
  std::vector<char> fixed(block.images.size(), 0);
  bool any_fixed = false;
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    fixed[i] = block.images[i].fixed && block.images[i].registered;
    any_fixed |= fixed[i] != 0;
  }
  if (any_fixed) {
    summary.anchor_points = triangulateTracks(block, options.triangulation, &fixed);
  } else if (!initialise(block, options, &summary)) {
    for (auto& im : block.images) im.note = "no pair of images gives a usable initial reconstruction";
    return summary;
  } else {
    adjust(block, options, false, &summary);
  }
  growBlock(block, options, &summary);
  refineBlock(block, options, &summary);
  // Images the refined block now sees well enough (their first PnP ran on a rougher block).
  const int before = block.registeredCount();
  growBlock(block, options, &summary);
  if (block.registeredCount() > before) refineBlock(block, options, &summary);
  for (auto& im : block.images)
    if (!im.registered && im.note.empty()) im.note = "too few tie points with the registered images";
  summary.images_registered = freeRegistered(block);
  summary.reprojection_rmse_px = block.reprojectionRmse();
  return summary;
}

}  // namespace volchange::registration
