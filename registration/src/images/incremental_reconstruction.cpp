#include <volchange/registration/incremental_reconstruction.h>

#include <volchange/registration/tracks.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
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
  if (!(initial_good_angle_deg > 0.0) || max_initial_pairs < 1 || !(min_model_fraction >= 0.0 && min_model_fraction <= 1.0)) {
    *error = "initial_good_angle_deg must be positive, max_initial_pairs at least 1, min_model_fraction in [0, 1]";
    return false;
  }
  if (local_bundle_images < 0 || !(global_bundle_growth > 1.0) || !(retry_growth > 0.0) || max_attempts < 1) {
    *error = "local_bundle_images must not be negative, global_bundle_growth over 1, retry_growth positive, "
             "max_attempts at least 1";
    return false;
  }
  return bundle.IsValid(error);
}

std::string ReconstructionSummary::BriefReport() const {
  std::ostringstream s;
  s << images_registered << " images registered";
  if (initial_pair_a >= 0)
    s << " from the initial pair " << initial_pair_a << "-" << initial_pair_b << " (" << initial_pairs_tried << " tried)";
  if (anchor_points > 0) s << " from " << anchor_points << " tie points of the fixed images";
  s << ", " << observations_rejected << " observations and " << points_rejected_for_angle
    << " narrow-angle points rejected, " << tracks_merged << " tracks merged, " << adjustments << " adjustments";
  if (failed_adjustments > 0) s << " (" << failed_adjustments << " failed, undone)";
  if (linear_solver_failures > 0) s << ", " << linear_solver_failures << " linear solver failures (damped, not fatal)";
  s << ", RMSE " << reprojection_rmse_px << " px";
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

// What a failed attempt (an initial pair that leads to a small block) puts back.
struct BlockState {
  std::vector<BlockCamera> cameras;
  std::vector<CameraPose> poses;
  std::vector<char> registered;
  std::vector<std::string> notes;
  std::vector<TiePoint> points;

  explicit BlockState(const ImageBlock& block) : cameras(block.cameras), points(block.points) {
    for (const auto& im : block.images) {
      poses.push_back(im.pose);
      registered.push_back(im.registered);
      notes.push_back(im.note);
    }
  }
  void restore(ImageBlock& block) const {
    block.cameras = cameras;
    block.points = points;
    for (std::size_t i = 0; i < block.images.size(); ++i) {
      block.images[i].pose = poses[i];
      block.images[i].registered = registered[i] != 0;
      block.images[i].note = notes[i];
    }
  }
};

int freeRegistered(const ImageBlock& block) {
  int n = 0;
  for (const auto& im : block.images) n += im.registered && !im.fixed ? 1 : 0;
  return n;
}

// ---- the initial pair

struct PairGeometry {
  const VerifiedPair* pair = nullptr;
  int inliers = 0;                 ///< essential-matrix inliers in front of both cameras
  double median_angle_deg = 0.0;   ///< of their rays
  double score = 0.0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// The relative pose of a pair from the essential matrix (the calibrated five-point RANSAC), and the
// angle at which its inliers' rays meet, taken between the ray directions (the triangulation angle of
// rays that meet exactly).
PairGeometry pairGeometry(const ImageBlock& block, const VerifiedPair& pair, const ReconstructionOptions& options) {
  PairGeometry g;
  g.pair = &pair;
  const int a = pair.image_a, b = pair.image_b;
  if (static_cast<int>(pair.matches.size()) < options.min_initial_points) return g;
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
  if (E.rows != 3 || E.cols != 3) return g;
  cv::Mat R, t;
  g.inliers = cv::recoverPose(E, na, nb, R, t, 1.0, cv::Point2d(0, 0), mask);
  cv::cv2eigen(R, g.R);
  cv::cv2eigen(t, g.t);
  std::vector<double> angles;
  for (int k = 0; k < mask.rows; ++k) {
    if (!mask.at<unsigned char>(k)) continue;
    const Eigen::Vector3d ra = Eigen::Vector3d(na[k].x, na[k].y, 1.0).normalized();
    const Eigen::Vector3d rb = g.R.transpose() * Eigen::Vector3d(nb[k].x, nb[k].y, 1.0).normalized();
    angles.push_back(std::acos(std::clamp(ra.dot(rb), -1.0, 1.0)) * 180.0 / M_PI);
  }
  if (angles.empty()) return g;
  std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
  g.median_angle_deg = angles[angles.size() / 2];
  if (g.inliers >= options.min_initial_points && g.median_angle_deg >= options.min_initial_angle_deg)
    g.score = g.inliers * std::min(1.0, g.median_angle_deg / options.initial_good_angle_deg);
  return g;
}

// The candidate pairs between free images, best score first (ties: the order of block.pairs).
std::vector<PairGeometry> rankInitialPairs(const ImageBlock& block, const ReconstructionOptions& options) {
  std::vector<PairGeometry> out;
  for (const auto& p : block.pairs) {
    if (block.images[p.image_a].fixed || block.images[p.image_b].fixed) continue;
    PairGeometry g = pairGeometry(block, p, options);
    if (g.score > 0.0) out.push_back(g);
  }
  std::stable_sort(out.begin(), out.end(), [](const PairGeometry& x, const PairGeometry& y) { return x.score > y.score; });
  return out;
}

// The pair's poses, its baseline scaled to the GPS distance so that the free network starts near metric
// scale, and its tracks triangulated.
bool startFromPair(ImageBlock& block, const PairGeometry& g, const ReconstructionOptions& options) {
  const int a = g.pair->image_a, b = g.pair->image_b;
  const auto& pa = block.images[a].prior;
  const auto& pb = block.images[b].prior;
  const double baseline = pa.valid && pb.valid && (pa.centre - pb.centre).norm() > 0.0 ? (pa.centre - pb.centre).norm() : 1.0;
  block.images[a].pose = CameraPose::fromRotationAndTranslation(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  block.images[b].pose = CameraPose::fromRotationAndTranslation(g.R, g.t.normalized() * baseline);
  block.images[a].registered = block.images[b].registered = true;
  return completeAndTriangulate(block, options.triangulation, options.max_error_px) >= options.min_initial_points;
}

// ---- the next image

// COLMAP's visibility pyramid: the image cut in 2^l x 2^l cells at levels l = 1..3, each cell holding a
// triangulated tie point scoring 2^l, so that points spread over the image count more than a cluster.
double visibilityScore(const ImageBlock& block, int image, const std::vector<Eigen::Vector2d>& pixels) {
  const CameraIntrinsics& c = block.intrinsicsOf(image);
  double score = 0.0;
  for (int level = 1; level <= 3; ++level) {
    const int cells = 1 << level;
    std::vector<char> occupied(cells * cells, 0);
    for (const auto& uv : pixels) {
      const int x = std::clamp(static_cast<int>(uv.x() / c.width * cells), 0, cells - 1);
      const int y = std::clamp(static_cast<int>(uv.y() / c.height * cells), 0, cells - 1);
      occupied[y * cells + x] = 1;
    }
    score += cells * std::accumulate(occupied.begin(), occupied.end(), 0);
  }
  return score;
}

// ---- adjustments

void countAdjustment(const BundleAdjustmentSummary& ba, ReconstructionSummary* summary) {
  ++summary->adjustments;
  summary->failed_adjustments += ba.failed ? 1 : 0;
  summary->linear_solver_failures += ba.linear_solver_failures;
}

// Observations over \p max_error_px, then points whose rays meet at less than the triangulation angle.
int filterBlock(ImageBlock& block, const ReconstructionOptions& options, double max_error_px, ReconstructionSummary* summary) {
  const int removed = block.removeObservationsOver(max_error_px);
  const int narrow = removeNarrowPoints(block, options.triangulation.min_angle_deg);
  summary->observations_rejected += removed;
  summary->points_rejected_for_angle += narrow;
  return removed;
}

void adjustGlobally(ImageBlock& block, const ReconstructionOptions& options, bool intrinsics, ReconstructionSummary* summary) {
  BundleAdjustmentOptions ba = options.bundle;
  ba.refine_intrinsics = intrinsics;
  if (options.colmap_losses) ba.loss = BundleAdjustmentOptions::Loss::Squared;
  // While the block grows, a rough optimum is enough: the next image and the final rounds refine it.
  ba.max_iterations = std::min(ba.max_iterations, intrinsics ? 50 : 25);
  summary->final_adjustment = adjustBundle(block, ba);
  countAdjustment(summary->final_adjustment, summary);
  const int removed = filterBlock(block, options, options.max_error_px, summary);
  completeAndTriangulate(block, options.triangulation, options.max_error_px);
  const int merged = mergeTracks(block, options.max_error_px);
  summary->tracks_merged += merged;
  summary->steps.push_back("global " + summary->final_adjustment.BriefReport() + ", " + std::to_string(removed) +
                           " removed, " + std::to_string(merged) + " tracks merged");
}

// The new image and the free images sharing most tie points with it, the rest of the block held: the new
// image's tie points settle where its neighbours see them, at a cost independent of the block's size.
void adjustLocally(ImageBlock& block, int image, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  std::vector<int> shared(block.images.size(), 0);
  for (const auto& p : block.points) {
    if (!p.triangulated) continue;
    bool seen = false;
    for (const auto& o : p.observations) seen |= o.image == image;
    if (!seen) continue;
    for (const auto& o : p.observations)
      if (o.image != image && block.images[o.image].registered && !block.images[o.image].fixed) ++shared[o.image];
  }
  std::vector<int> order(block.images.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return shared[x] > shared[y]; });
  std::vector<char> local(block.images.size(), 0);
  local[image] = 1;
  for (int k = 0; k < std::min<int>(options.local_bundle_images, static_cast<int>(order.size())); ++k)
    if (shared[order[k]] > 0) local[order[k]] = 1;
  std::vector<char> was_fixed(block.images.size(), 0);
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    was_fixed[i] = block.images[i].fixed;
    if (block.images[i].registered && !local[i]) block.images[i].fixed = true;
  }
  BundleAdjustmentOptions ba = options.bundle;
  ba.refine_intrinsics = false;
  if (options.colmap_losses) ba.loss = BundleAdjustmentOptions::Loss::SoftL1;
  ba.max_iterations = std::min(ba.max_iterations, 25);
  const BundleAdjustmentSummary s = adjustBundle(block, ba);
  for (std::size_t i = 0; i < block.images.size(); ++i) block.images[i].fixed = was_fixed[i] != 0;
  countAdjustment(s, summary);
  const int removed = filterBlock(block, options, options.max_error_px, summary);
  completeAndTriangulate(block, options.triangulation, options.max_error_px);
  const int merged = mergeTracks(block, options.max_error_px);
  summary->tracks_merged += merged;
  summary->steps.push_back("local " + s.BriefReport() + ", " + std::to_string(removed) + " removed, " +
                           std::to_string(merged) + " tracks merged");
}

// ---- growth

struct ImageAttempts {
  int attempts = 0;
  int visible_at_failure = 0;
};

// Registers every image it can, the best seen first; adjusts the block as it grows. An image that failed
// is tried again when more of its tie points are triangulated.
void growBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  const int total = static_cast<int>(block.images.size());
  std::vector<ImageAttempts> tried(total);
  int at_last_global = std::max(1, freeRegistered(block));
  const bool anchored = std::any_of(block.images.begin(), block.images.end(),
                                    [](const BlockImage& im) { return im.fixed && im.registered; });
  for (;;) {
    std::vector<std::vector<Eigen::Vector2d>> visible(total);
    for (const auto& p : block.points)
      if (p.triangulated)
        for (const auto& o : p.matched)
          if (!block.images[o.image].registered) visible[o.image].push_back(block.measured(o));
    std::vector<std::pair<double, int>> candidates;  // (-score, image): best first, ties by index
    for (int i = 0; i < total; ++i) {
      const auto& im = block.images[i];
      const int n = static_cast<int>(visible[i].size());
      if (im.registered || im.fixed || n < options.min_pnp_inliers || tried[i].attempts >= options.max_attempts) continue;
      if (tried[i].attempts > 0 && n < (1.0 + options.retry_growth) * tried[i].visible_at_failure) continue;
      candidates.emplace_back(-visibilityScore(block, i, visible[i]), i);
    }
    std::sort(candidates.begin(), candidates.end());
    int registered = -1;
    for (const auto& [score, i] : candidates) {
      int found = 0;
      const int inliers = registerImageByPnp(block, i, options, {}, &found);
      const int n = static_cast<int>(visible[i].size());
      summary->steps.push_back("image " + std::to_string(i) + ": PnP " + std::to_string(found) + " inliers of " +
                               std::to_string(n) + (inliers > 0 ? ", registered" : ", not registered"));
      if (inliers > 0) {
        registered = i;
        break;
      }
      ++tried[i].attempts;
      tried[i].visible_at_failure = n;
      block.images[i].note = "too few PnP inliers: " + std::to_string(found) + " of its " + std::to_string(n) +
                             " tie points with the registered images agree with one pose (" +
                             std::to_string(options.min_pnp_inliers) + " needed)";
    }
    if (registered < 0) break;
    completeAndTriangulate(block, options.triangulation, options.max_error_px);
    const int n = freeRegistered(block);
    reportProgress(options.progress, "bundle adjustment", static_cast<double>(block.registeredCount()) / total);
    // A free network's first images get a global adjustment each, which fixes its shape; against a fixed
    // date the shape is held, and the local adjustments carry the block to the growth threshold.
    if (n >= at_last_global * options.global_bundle_growth || (n <= 4 && !anchored)) {
      // Focal length and radial distortion once enough images constrain them: an initial focal a few
      // percent off otherwise makes every new PnP pose worse than the last.
      adjustGlobally(block, options, n >= 6, summary);
      at_last_global = n;
    } else {
      adjustLocally(block, registered, options, summary);
    }
  }
}

// Why each image left unregistered is: the note a failed PnP left, or what it lacked before any.
void explainUnregistered(ImageBlock& block, const ReconstructionOptions& options) {
  std::vector<int> matched(block.images.size(), 0), visible(block.images.size(), 0);
  for (const auto& p : block.pairs) {
    matched[p.image_a] += static_cast<int>(p.matches.size());
    matched[p.image_b] += static_cast<int>(p.matches.size());
  }
  for (const auto& p : block.points)
    if (p.triangulated)
      for (const auto& o : p.matched) ++visible[o.image];
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    auto& im = block.images[i];
    if (im.registered || im.fixed || !im.note.empty()) continue;
    if (matched[i] == 0)
      im.note = "no matches: no image of its date or of the fixed date shares enough verified matches with it";
    else
      im.note = "too few tie points with the registered images: " + std::to_string(visible[i]) + " (" +
                std::to_string(options.min_pnp_inliers) + " needed for PnP)";
  }
}

// One reconstruction from what the block holds (an initial pair registered, or fixed images).
void reconstructFromSeed(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  adjustGlobally(block, options, false, summary);
  growBlock(block, options, summary);
  refineBlock(block, options, summary);
  // Images the refined block now sees well enough (their first PnP ran on a rougher block).
  const int before = block.registeredCount();
  growBlock(block, options, summary);
  if (block.registeredCount() > before) refineBlock(block, options, summary);
}

}  // namespace


int completeAndTriangulate(ImageBlock& block, const TriangulationOptions& triangulation, double max_error_px) {
  int n = 0;
  for (auto& p : block.points) {
    if (p.triangulated) {
      for (const auto& o : p.matched) {
        if (!block.images[o.image].registered) continue;
        const bool present = std::any_of(p.observations.begin(), p.observations.end(),
                                          [&](const Observation& q) { return q.image == o.image; });
        if (!present && block.reprojectionError(o, p.position) <= max_error_px) p.observations.push_back(o);
      }
      continue;
    }
    TiePoint candidate = p;
    candidate.observations = p.matched;
    if (!triangulatePoint(block, triangulation, &candidate)) continue;
    p.position = candidate.position;
    p.triangulated = true;
    // Those of unregistered images join when their image is registered, checked against its pose then.
    p.observations.clear();
    for (const auto& o : p.matched)
      if (block.images[o.image].registered && block.reprojectionError(o, p.position) <= max_error_px)
        p.observations.push_back(o);
    ++n;
  }
  return n;
}

int estimatePoseByPnp(const ImageBlock& block, int image, const std::vector<Correspondence2d3d>& correspondences,
                      const ReconstructionOptions& options, CameraPose* pose, int* found) {
  if (found) *found = 0;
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
  if (found) *found = static_cast<int>(inliers.size());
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
                       const std::vector<char>& use_point, int* found) {
  std::vector<Correspondence2d3d> correspondences;
  for (std::size_t p = 0; p < block.points.size(); ++p) {
    const auto& tp = block.points[p];
    if (!tp.triangulated || (!use_point.empty() && !use_point[p])) continue;
    for (const auto& o : tp.matched)
      if (o.image == image) correspondences.push_back({tp.position, block.measured(o)});
  }
  BlockImage& im = block.images[image];
  const int inliers = estimatePoseByPnp(block, image, correspondences, options, &im.pose, found);
  if (inliers == 0) return 0;
  im.registered = true;
  im.note.clear();
  // Its observations of the triangulated points are those its pose explains: an observation a track
  // carried while the image was unregistered was never checked.
  for (auto& tp : block.points) {
    if (!tp.triangulated) continue;
    auto& obs = tp.observations;
    obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const Observation& q) { return q.image == image; }), obs.end());
    for (const auto& o : tp.matched)
      if (o.image == image && block.reprojectionError(o, tp.position) <= options.max_error_px) obs.push_back(o);
  }
  return inliers;
}

int refineBlock(ImageBlock& block, const ReconstructionOptions& options, ReconstructionSummary* summary) {
  const int before = summary->observations_rejected;
  for (int round = 0; round < 2; ++round) adjustGlobally(block, options, true, summary);
  // Repeated removal at the final threshold: each adjustment moves the block a little towards the
  // consistent tie points, which lets the next round see the inconsistent ones more clearly.
  for (int round = 0; round < 4; ++round) {
    BundleAdjustmentOptions ba = options.bundle;
    ba.refine_intrinsics = true;
    if (options.final_squared_loss || options.colmap_losses) ba.loss = BundleAdjustmentOptions::Loss::Squared;
    summary->final_adjustment = adjustBundle(block, ba);
    countAdjustment(summary->final_adjustment, summary);
    const int removed = filterBlock(block, options, options.final_max_error_px, summary);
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
  for (auto& p : block.points)
    if (p.matched.empty()) p.matched = p.observations;
  int free_images = 0;
  for (const auto& im : block.images) free_images += im.fixed ? 0 : 1;
  if (any_fixed) {
    summary.anchor_points = triangulateTracks(block, options.triangulation, &fixed);
    reconstructFromSeed(block, options, &summary);
  } else {
    const std::vector<PairGeometry> pairs = rankInitialPairs(block, options);
    const BlockState start(block);
    std::optional<BlockState> best;
    ReconstructionSummary best_summary;
    int best_count = -1;
    for (std::size_t k = 0; k < pairs.size() && summary.initial_pairs_tried < options.max_initial_pairs; ++k) {
      start.restore(block);
      ReconstructionSummary attempt;
      attempt.initial_pairs_tried = summary.initial_pairs_tried + 1;
      if (!startFromPair(block, pairs[k], options)) continue;
      attempt.initial_pair_a = pairs[k].pair->image_a;
      attempt.initial_pair_b = pairs[k].pair->image_b;
      attempt.steps.push_back("initial pair " + std::to_string(attempt.initial_pair_a) + "-" +
                              std::to_string(attempt.initial_pair_b) + ": " + std::to_string(pairs[k].inliers) +
                              " inliers, median angle " + std::to_string(pairs[k].median_angle_deg) + " deg");
      reconstructFromSeed(block, options, &attempt);
      summary.initial_pairs_tried = attempt.initial_pairs_tried;
      const int count = freeRegistered(block);
      if (count > best_count) {
        best_count = count;
        best.emplace(block);
        best_summary = attempt;
      }
      if (count >= options.min_model_fraction * free_images) break;
    }
    if (!best) {
      start.restore(block);
      for (auto& im : block.images)
        if (!im.fixed)
          im.note = "no initial reconstruction: none of the " + std::to_string(block.pairs.size()) +
                    " matched pairs has " + std::to_string(options.min_initial_points) +
                    " essential-matrix inliers meeting at a median angle of " +
                    std::to_string(options.min_initial_angle_deg) + " deg";
      return summary;
    }
    best->restore(block);
    best_summary.initial_pairs_tried = summary.initial_pairs_tried;
    summary = std::move(best_summary);
  }
  explainUnregistered(block, options);
  summary.images_registered = freeRegistered(block);
  summary.reprojection_rmse_px = block.reprojectionRmse();
  return summary;
}

}  // namespace volchange::registration
