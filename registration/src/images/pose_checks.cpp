#include <volchange/registration/pose_checks.h>

#include <volchange/registration/similarity_datum.h>
#include <volchange/registration/triangulation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace volchange::registration {

bool PoseCheckOptions::IsValid(std::string* error) const {
  if (!(prior_tolerance_sigmas > 0.0) || !(contradiction_ratio > 1.0) || min_check_observations < 6 ||
      min_images_for_scatter < 3) {
    *error = "pose checks: prior_tolerance_sigmas must be positive, contradiction_ratio over 1, "
             "min_check_observations at least 6 and min_images_for_scatter at least 3";
    return false;
  }
  return true;
}

void PoseCheckResult::merge(const PoseCheckResult& later) {
  re_estimated += later.re_estimated;
  unregistered += later.unregistered;
  messages.insert(messages.end(), later.messages.begin(), later.messages.end());
  images = later.images;
}

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// The chi-square median with 3 degrees of freedom: a centre error of sigma per axis has a squared
// distance of median 2.366 sigma^2.
constexpr double kChiSquare3Median = 2.366;

// The block's own GPS scatter: what the priors' stated sigma claims, measured on the registered centres.
double robustPriorSigma(const ImageBlock& block, int min_images) {
  std::vector<double> d2;
  for (const auto& im : block.images)
    if (im.registered && !im.fixed && im.prior.valid) d2.push_back((im.pose.centre() - im.prior.centre).squaredNorm());
  if (static_cast<int>(d2.size()) < min_images) return 0.0;
  std::nth_element(d2.begin(), d2.begin() + d2.size() / 2, d2.end());
  return std::sqrt(d2[d2.size() / 2] / kChiSquare3Median);
}

int agreeing(const ImageBlock& block, int image, const CameraPose& pose, const std::vector<Correspondence2d3d>& set,
             double threshold_px) {
  int n = 0;
  Eigen::Vector2d uv;
  for (const auto& c : set)
    if (block.intrinsicsOf(image).project(pose, c.point, &uv) && (uv - c.pixel).norm() <= threshold_px) ++n;
  return n;
}

// A pose judged by a set of tie points: how many agree with it, and with the pose a PnP on the same set
// finds. Both counted at the adjustment's final threshold, which the observations of a sound pose pass.
struct Judgement {
  bool usable = false;  ///< enough points to judge
  int agreeing = 0;
  int candidate_inliers = 0;  ///< the PnP's; 0 when it found no pose
  int candidate_agreeing = 0;
  CameraPose candidate;
  bool contradicts(double ratio) const { return usable && candidate_agreeing > ratio * agreeing; }
};

Judgement judge(const ImageBlock& block, int image, const std::vector<Correspondence2d3d>& set,
                const PoseCheckOptions& options, const ReconstructionOptions& reconstruction) {
  Judgement j;
  j.usable = static_cast<int>(set.size()) >= options.min_check_observations;
  if (!j.usable) return j;
  const double threshold = reconstruction.final_max_error_px;
  j.agreeing = agreeing(block, image, block.images[image].pose, set, threshold);
  j.candidate_inliers = estimatePoseByPnp(block, image, set, reconstruction, &j.candidate);
  if (j.candidate_inliers > 0) j.candidate_agreeing = agreeing(block, image, j.candidate, set, threshold);
  return j;
}

}  // namespace

PoseCheckResult checkPoses(ImageBlock& block, const std::vector<TiePoint>& tracks, const PoseCheckOptions& options,
                           const ReconstructionOptions& reconstruction) {
  PoseCheckResult result;
  const int n_images = static_cast<int>(block.images.size());
  std::vector<char> fixed(n_images, 0), free(n_images, 0);
  for (int i = 0; i < n_images; ++i) {
    const BlockImage& im = block.images[i];
    fixed[i] = im.fixed && im.registered;
    free[i] = !im.fixed && im.registered;
  }
  std::vector<std::vector<int>> tracks_of(n_images);
  for (std::size_t p = 0; p < tracks.size(); ++p)
    for (const auto& o : tracks[p].observations) tracks_of[o.image].push_back(static_cast<int>(p));
  // Anchors: the tracks placed by the fixed date alone, from all its observations, so that nothing the
  // new date did can move them.
  std::vector<TiePoint> anchors = tracks;
  for (auto& a : anchors) a.triangulated = triangulatePoint(block, reconstruction.triangulation, &a, &fixed);
  result.prior_sigma_m = robustPriorSigma(block, options.min_images_for_scatter);
  // The new date sits in the fixed date's frame, which that date's own GPS placed: its datum error (a
  // rotation of a few decimetres over a short block) grows with the distance from the fixed images, and a
  // date flown beyond them (the second half of a walk) meets its GPS a metre off without any wrong pose.
  // The priors judge each image by its distance to its prior, or after the similarity that takes the
  // date's centres onto them, whichever is nearer.
  Similarity to_priors;
  {
    std::vector<Eigen::Vector3d> from, to;
    std::vector<double> sigmas;
    for (int i = 0; i < n_images; ++i)
      if (free[i] && block.images[i].prior.valid) {
        from.push_back(block.images[i].pose.centre());
        to.push_back(block.images[i].prior.centre);
        sigmas.push_back(block.images[i].prior.sigma_m);
      }
    if (from.size() >= 4) {
      std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
      const RobustSimilarity fit = estimateRobustSimilarity(from, to, 3.0 * sigmas[sigmas.size() / 2]);
      if (fit.valid) to_priors = fit.transform;
    }
  }

  // Every image is judged against the poses as the reconstruction left them; the verdicts are applied after.
  std::vector<CameraPose> new_pose(n_images);
  std::vector<char> act(n_images, 0), keep(n_images, 0);
  for (int i = 0; i < n_images; ++i) {
    if (!free[i]) continue;
    BlockImage& im = block.images[i];
    ++result.checked;
    ImagePoseCheck record;
    record.name = im.name;
    std::vector<char> mates = free;
    mates[i] = 0;
    std::vector<Correspondence2d3d> neighbours, anchored;
    for (int p : tracks_of[i]) {
      for (const auto& o : tracks[p].observations) {
        if (o.image != i) continue;
        TiePoint t = tracks[p];
        if (triangulatePoint(block, reconstruction.triangulation, &t, &mates))
          neighbours.push_back({t.position, block.measured(o)});
        if (anchors[p].triangulated) anchored.push_back({anchors[p].position, block.measured(o)});
      }
    }
    const double threshold = reconstruction.final_max_error_px;
    const Judgement by_mates = judge(block, i, neighbours, options, reconstruction);
    // The fixed date judges the pose only where the date-mates cannot: a look-alike part puts most of an
    // image's anchors in a place the stable rest contradicts.
    const Judgement by_anchors = by_mates.usable ? Judgement() : judge(block, i, anchored, options, reconstruction);
    record.neighbour_points = static_cast<int>(neighbours.size());
    record.neighbour_agreeing = by_mates.agreeing;
    record.neighbour_agreeing_other_pose = by_mates.candidate_agreeing;
    record.anchor_points = static_cast<int>(anchored.size());
    record.anchor_agreeing = agreeing(block, i, im.pose, anchored, threshold);

    const double sigma = result.prior_sigma_m > 0.0 ? std::min(im.prior.sigma_m, result.prior_sigma_m) : im.prior.sigma_m;
    const double tolerance = options.prior_tolerance_sigmas * sigma;
    auto priorDistance = [&](const CameraPose& pose) {
      if (!im.prior.valid) return 0.0;
      // The nearer of the two: the fit only forgives the datum's error, never adds its own noise.
      return std::min((pose.centre() - im.prior.centre).norm(), (to_priors.apply(pose.centre()) - im.prior.centre).norm());
    };
    record.prior_distance_m = im.prior.valid ? priorDistance(im.pose) : -1.0;
    const bool prior_ok = priorDistance(im.pose) <= tolerance;
    const Judgement& judging = by_mates.usable ? by_mates : by_anchors;
    const bool contradicted = judging.contradicts(options.contradiction_ratio);
    if (prior_ok && !contradicted) {
      record.verdict = "kept";
      result.images.push_back(record);
      continue;
    }
    std::string why;
    if (contradicted)
      why = std::string(by_mates.usable ? "its date's other images" : "the fixed date") + " contradict its pose (" +
            std::to_string(judging.agreeing) + " of " +
            std::to_string(by_mates.usable ? record.neighbour_points : record.anchor_points) + " tie points agree, " +
            std::to_string(judging.candidate_agreeing) + " with another pose)";
    else
      why = "its centre is " + fmt(priorDistance(im.pose)) + " m from its GPS prior, with or without its date fitted to its GPS (tolerance " +
            fmt(tolerance) + " m)";
    const CameraPose& candidate = judging.candidate;
    const int confirming = judging.candidate_inliers > 0 ? agreeing(block, i, candidate, anchored, threshold) : 0;
    const bool candidate_ok = judging.candidate_inliers > 0 && confirming >= options.min_check_observations &&
                              priorDistance(candidate) <= tolerance;
    act[i] = 1;
    if (candidate_ok) {
      new_pose[i] = candidate;
      keep[i] = 1;
      im.note = "re-estimated from " + std::to_string(judging.candidate_agreeing) + " tie points, " +
                std::to_string(confirming) + " of them confirmed by the fixed date (" + why + ")";
      record.verdict = "re-estimated";
      ++result.re_estimated;
    } else {
      im.note = "not registered: " + why + ", and " +
                (judging.candidate_inliers == 0 ? std::string("no other pose is consistent")
                 : confirming < options.min_check_observations
                     ? "the fixed date confirms the other pose through " + std::to_string(confirming) + " tie points only"
                     : "the other pose is " + fmt(priorDistance(candidate)) + " m from its GPS prior");
      record.verdict = "not registered";
      ++result.unregistered;
    }
    result.messages.push_back(im.name + ": " + im.note);
    result.images.push_back(record);
  }

  for (int i = 0; i < n_images; ++i) {
    if (!act[i]) continue;
    if (!keep[i]) {
      block.images[i].registered = false;
      continue;
    }
    block.images[i].pose = new_pose[i];
    // Its observations are judged anew against the new pose: those the wrong pose made outliers come back,
    // those it fitted go (the adjustment's robust loss alone lets hundreds of them pull the image back).
    for (int p : tracks_of[i]) {
      TiePoint& point = block.points[p];
      auto& obs = point.observations;
      obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const Observation& q) { return q.image == i; }), obs.end());
      for (const auto& o : tracks[p].observations)
        if (o.image == i && (!point.triangulated || block.reprojectionError(o, point.position) <= reconstruction.max_error_px))
          obs.push_back(o);
    }
  }
  return result;
}

}  // namespace volchange::registration
