#include <volchange/registration/cross_date_consensus.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

namespace volchange::registration {

bool CrossDateConsensusOptions::IsValid(std::string* error) const {
  if (!(threshold_pixels > 0.0) || min_set_points < 3 || !(min_followed_fraction > 0.0 && min_followed_fraction <= 1.0)) {
    *error = "cross-date consensus: threshold_pixels must be positive, min_set_points at least 3 and "
             "min_followed_fraction in (0, 1]";
    return false;
  }
  return true;
}

namespace {

double planFootprint(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 3) return 0.0;
  std::vector<cv::Point2f> plan, hull;
  // Relative to the first point: georeferenced coordinates lose their metres in float otherwise.
  for (const auto& p : points) plan.emplace_back(static_cast<float>(p.x() - points[0].x()), static_cast<float>(p.y() - points[0].y()));
  cv::convexHull(plan, hull);
  return cv::contourArea(hull);
}

}  // namespace

CrossDateConsensus crossDateConsensus(const ImageBlock& block, const std::vector<TiePoint>& tracks,
                                      const TriangulationOptions& triangulation, const CrossDateConsensusOptions& options) {
  CrossDateConsensus result;
  const int n_images = static_cast<int>(block.images.size());
  std::vector<char> fixed(n_images, 0), free(n_images, 0);
  for (int i = 0; i < n_images; ++i) {
    fixed[i] = block.images[i].fixed && block.images[i].registered;
    free[i] = !block.images[i].fixed && block.images[i].registered;
  }
  std::vector<Eigen::Vector3d> old_place, new_place;
  std::vector<double> footprints;
  std::vector<int> track_index;
  result.track_set.assign(tracks.size(), -1);
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const TiePoint& track = tracks[t];
    TiePoint a = track, b = track;
    if (!triangulatePoint(block, triangulation, &a, &fixed) || !triangulatePoint(block, triangulation, &b, &free)) continue;
    track_index.push_back(static_cast<int>(t));
    old_place.push_back(a.position);
    new_place.push_back(b.position);
    double nearest = -1.0;
    for (const auto& o : track.observations) {
      if (!free[o.image]) continue;
      const double pixel = block.images[o.image].pose.toCamera(b.position).z() / block.intrinsicsOf(o.image).focal();
      if (nearest < 0.0 || pixel < nearest) nearest = pixel;
    }
    footprints.push_back(nearest);
  }
  result.cross_date_tracks = static_cast<int>(old_place.size());
  char line[400];
  if (result.cross_date_tracks < options.min_set_points) {
    std::snprintf(line, sizeof line, "cross-date consensus: only %d tracks placed by both dates, not judged",
                  result.cross_date_tracks);
    result.message = line;
    return result;
  }
  std::nth_element(footprints.begin(), footprints.begin() + footprints.size() / 2, footprints.end());
  result.threshold_m = options.threshold_pixels * footprints[footprints.size() / 2];

  std::vector<int> remaining(old_place.size());
  for (std::size_t k = 0; k < remaining.size(); ++k) remaining[k] = static_cast<int>(k);
  for (int round = 0; round < 2 && static_cast<int>(remaining.size()) >= options.min_set_points; ++round) {
    std::vector<Eigen::Vector3d> from, to;
    for (int k : remaining) {
      from.push_back(old_place[k]);
      to.push_back(new_place[k]);
    }
    const RobustSimilarity fit = estimateRobustSimilarity(from, to, result.threshold_m);
    if (!fit.valid || fit.inlier_count < options.min_set_points) break;
    ConsistentTrackSet set;
    set.tracks = fit.inlier_count;
    set.motion = fit.transform;
    std::vector<Eigen::Vector3d> members;
    std::vector<int> rest;
    int followed = 0;
    for (std::size_t j = 0; j < remaining.size(); ++j) {
      if (!fit.inliers[j]) {
        rest.push_back(remaining[j]);
        continue;
      }
      members.push_back(to[j]);
      result.track_set[track_index[remaining[j]]] = static_cast<int>(result.sets.size());
      followed += (to[j] - from[j]).norm() <= result.threshold_m ? 1 : 0;
    }
    set.footprint_m2 = planFootprint(members);
    set.followed_fraction = static_cast<double>(followed) / set.tracks;
    result.sets.push_back(set);
    remaining = std::move(rest);
  }
  if (result.sets.empty()) {
    result.follows_stable_set = false;
    std::snprintf(line, sizeof line,
                  "cross-date consensus: no %d of the %d tracks placed by both dates agree on one motion within %.3f m",
                  options.min_set_points, result.cross_date_tracks, result.threshold_m);
    result.message = line;
    return result;
  }
  result.stable_set = 0;
  for (int s = 1; s < static_cast<int>(result.sets.size()); ++s)
    if (result.sets[s].footprint_m2 > result.sets[result.stable_set].footprint_m2) result.stable_set = s;
  const ConsistentTrackSet& stable = result.sets[result.stable_set];
  result.follows_stable_set = stable.followed_fraction >= options.min_followed_fraction;
  int n = std::snprintf(line, sizeof line,
                        "cross-date consensus: %d tracks placed by both dates; the stable site (%d tracks over %.0f m2) "
                        "%s: %.0f%% of it within %.3f m",
                        result.cross_date_tracks, stable.tracks, stable.footprint_m2,
                        result.follows_stable_set ? "is followed" : "is NOT followed, the date is bent onto change",
                        100.0 * stable.followed_fraction, result.threshold_m);
  for (int s = 0; s < static_cast<int>(result.sets.size()); ++s) {
    if (s == result.stable_set || n >= static_cast<int>(sizeof line)) continue;
    n += std::snprintf(line + n, sizeof line - n, "; a second consistent set (%d tracks over %.0f m2, %.0f%% followed): change",
                       result.sets[s].tracks, result.sets[s].footprint_m2, 100.0 * result.sets[s].followed_fraction);
  }
  result.message = line;
  return result;
}

}  // namespace volchange::registration
