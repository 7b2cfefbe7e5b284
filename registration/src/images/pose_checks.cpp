#include <volchange/registration/pose_checks.h>

#include <volchange/registration/triangulation.h>

#include <algorithm>
#include <cstdio>

namespace volchange::registration {

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace

PoseCheckResult checkPoses(ImageBlock& block, const PoseCheckOptions& options,
                           const ReconstructionOptions& reconstruction) {
  PoseCheckResult result;
  std::vector<char> fixed(block.images.size(), 0);
  for (std::size_t i = 0; i < block.images.size(); ++i) fixed[i] = block.images[i].fixed && block.images[i].registered;
  // Anchors: tie points placed by the fixed date alone, so that nothing the new date did can move them.
  std::vector<TiePoint> anchors = block.points;
  std::vector<char> is_anchor(anchors.size(), 0);
  for (std::size_t p = 0; p < anchors.size(); ++p) {
    anchors[p].triangulated = triangulatePoint(block, reconstruction.triangulation, &anchors[p], &fixed);
    is_anchor[p] = anchors[p].triangulated;
  }

  for (int i = 0; i < static_cast<int>(block.images.size()); ++i) {
    BlockImage& im = block.images[i];
    if (!im.registered || im.fixed) continue;
    ++result.checked;
    std::vector<double> errors;
    for (std::size_t p = 0; p < anchors.size(); ++p) {
      if (!is_anchor[p]) continue;
      for (const auto& o : anchors[p].observations)
        if (o.image == i) errors.push_back(block.reprojectionError(o, anchors[p].position));
    }
    const bool anchored = static_cast<int>(errors.size()) >= options.min_anchor_observations;
    const double anchor_median = median(errors);
    const double prior_distance = im.prior.valid ? (im.pose.centre() - im.prior.centre).norm() : 0.0;
    const bool prior_ok = !im.prior.valid || prior_distance <= options.prior_tolerance_sigmas * im.prior.sigma_m;
    const bool anchors_ok = !anchored || anchor_median <= options.max_anchor_median_px;
    if (prior_ok && anchors_ok) continue;

    const std::string why = !anchors_ok ? "the fixed date's tie points reproject at a median " + fmt(anchor_median) + " px"
                                        : "its centre is " + fmt(prior_distance) + " m from its GPS prior (sigma " +
                                              fmt(im.prior.sigma_m) + " m)";
    const CameraPose before = im.pose;
    // PnP on the anchors alone: the block's points are swapped out for the anchors for this one call.
    int inliers = 0;
    if (anchored) {
      std::swap(block.points, anchors);
      inliers = registerImageByPnp(block, i, reconstruction, is_anchor);
      std::swap(block.points, anchors);
    }
    const CameraPose candidate = im.pose;
    const bool candidate_ok =
        inliers > 0 && (!im.prior.valid ||
                        (candidate.centre() - im.prior.centre).norm() <= options.prior_tolerance_sigmas * im.prior.sigma_m);
    if (candidate_ok) {
      im.pose = candidate;
      im.note = "re-estimated from " + std::to_string(inliers) + " tie points of the fixed date (" + why + ")";
      ++result.re_estimated;
    } else {
      im.pose = before;
      im.registered = false;
      im.note = "not registered: " + why + (anchored ? ", and the fixed date's tie points alone give no consistent pose"
                                                     : ", and too few tie points with the fixed date to re-estimate it");
      ++result.unregistered;
    }
    result.messages.push_back(im.name + ": " + im.note);
  }
  return result;
}

}  // namespace volchange::registration
