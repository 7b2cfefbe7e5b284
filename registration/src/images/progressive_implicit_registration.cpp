#include <volchange/registration/progressive_implicit_registration.h>

#include <volchange/common/error.h>
#include <volchange/registration/pair_selection.h>
#include <volchange/registration/similarity_datum.h>
#include <volchange/registration/tracks.h>

#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>

namespace volchange::registration {

const char* strategyName(RegistrationStrategy strategy) {
  switch (strategy) {
    case RegistrationStrategy::Progressive: return "progressive";
    case RegistrationStrategy::JointAdjustment: return "joint";
    case RegistrationStrategy::IndependentGps: return "independent-gps";
  }
  return "unknown";
}

std::string DateSummary::BriefReport() const {
  std::ostringstream s;
  s << name << ": " << images_registered << "/" << images_given << " images registered, " << tie_points
    << " tie points (" << cross_date_tie_points << " cross-date), " << observations_rejected
    << " observations rejected, RMSE " << reprojection_rmse_px << " px, " << seconds << " s";
  if (failed_adjustments + linear_solver_failures > 0)
    s << "; Ceres: " << failed_adjustments << " adjustments failed (undone), " << linear_solver_failures
      << " linear solver failures (damped)";
  return s.str();
}

std::string DateSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n  pairs: " << pairs_matched << " of " << pairs_tried << " matched\n  " << reconstruction << "\n";
  if (gps_inliers > 0) {
    s << "  datum: " << gps_inliers << " GPS positions kept, RMSE " << gps_rmse_m << " m, rotation fixed to "
      << datum_rotation_sigma_deg << " deg (1 sigma) about the weakest axis\n";
    // A degree tilts heights by 1.7 cm a metre from the axis: more shows in the volumes of a wide site.
    if (datum_rotation_sigma_deg > 1.0)
      s << "  warning: the GPS positions fix the block's tilt about their longest spread poorly (GPS noise over "
           "too narrow a block, or a single flight line): heights tilt with it across the site; a wider block or "
           "ground control fixes it\n";
  }
  s << "  pose checks (each image against its date's other images, the fixed date and its prior): " << checks.checked
    << " checked, " << checks.re_estimated << " re-estimated, " << checks.unregistered << " not registered";
  if (checks.prior_sigma_m > 0.0) s << "; the priors scatter by " << checks.prior_sigma_m << " m (robust, per axis)";
  int anchors = 0, agreeing = 0;
  for (const auto& c : checks.images) {
    anchors += c.anchor_points;
    agreeing += c.anchor_agreeing;
  }
  // What the fixed date matched and the poses do not explain is change, or a look-alike of the old site.
  if (anchors > 0)
    s << "; " << agreeing << " of " << anchors << " observations of the fixed date's tie points agree with the poses";
  s << "\n";
  for (const auto& m : checks.messages) s << "    " << m << "\n";
  if (!consensus.message.empty()) s << "  " << consensus.message << "\n";
  s << adjustment;
  return s.str();
}

bool ProgressiveImplicitRegistration::Options::IsValid(std::string* error) const {
  if (!features.IsValid(error) || !matching.IsValid(error) || !reconstruction.IsValid(error) || !checks.IsValid(error))
    return false;
  if (neighbours_within < 1 || neighbours_across < 1) {
    *error = "neighbours_within and neighbours_across must be at least 1";
    return false;
  }
  if (!(default_focal_factor > 0.0) || num_threads < 1) {
    *error = "default_focal_factor must be positive and num_threads at least 1";
    return false;
  }
  if (!(shared_calibration_tolerance >= 0.0)) {
    *error = "shared_calibration_tolerance must not be negative";
    return false;
  }
  if (!(full_size_pixels >= 0.0)) {
    *error = "full_size_pixels must not be negative";
    return false;
  }
  return true;
}

void ProgressiveImplicitRegistration::setOptions(const Options& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("registration options: " + error);
  options_ = options;
  options_.reconstruction.progress = options.progress;
  match_cache_.clear();
}

void ProgressiveImplicitRegistration::extractFeatures(ImageBlock& block, const std::vector<int>& images) const {
  if (images.empty()) return;
  FeatureOptions features = options_.features;
  if (features.max_image_size > 0 && options_.full_size_pixels > 0.0 &&
      static_cast<double>(block.images.size()) * imagePixels(block.images[images.front()].path) <= options_.full_size_pixels)
    features.max_image_size = 0;
  parallelForEach(
      images.size(), 1, options_.num_threads,
      [&](int k) { block.images[images[k]].features = registration::extractFeatures(block.images[images[k]].path, features); },
      options_.progress, "feature extraction");
}

ImageBlock ProgressiveImplicitRegistration::makeNewDate(const DateInput& date, int date_index) const {
  if (date.images.empty()) throw Error("date " + date.name + ": no image given");
  ImageBlock block;
  std::vector<int> all;
  for (const auto& in : date.images) {
    BlockImage im;
    im.path = in.path;
    im.name = in.name.empty() ? std::filesystem::path(in.path).filename().string() : in.name;
    im.date = date_index;
    im.prior = in.prior;
    all.push_back(static_cast<int>(block.images.size()));
    block.images.push_back(std::move(im));
  }
  extractFeatures(block, all);
  // One camera per image size: a date flown with one camera self-calibrates one set of intrinsics.
  std::map<std::pair<int, int>, int> camera_of_size;
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    BlockImage& im = block.images[i];
    const ImageFeatures& f = im.features;
    const auto key = std::make_pair(f.original_width, f.original_height);
    auto it = camera_of_size.find(key);
    if (it == camera_of_size.end()) {
      const double scale = f.scaleToOriginal();
      const auto& focal = date.images[i].focal_px;
      const double focal_working = focal ? *focal / scale : options_.default_focal_factor * std::max(f.width, f.height);
      BlockCamera cam;
      cam.intrinsics = CameraIntrinsics::fromFocal(f.width, f.height, focal_working, scale);
      if (const auto& pp = date.images[i].principal_point_px) {
        cam.principal_point_prior = ((*pp).array() + 0.5) / scale - 0.5;
        cam.intrinsics.params[CameraIntrinsics::kCx] = cam.principal_point_prior->x();
        cam.intrinsics.params[CameraIntrinsics::kCy] = cam.principal_point_prior->y();
      }
      cam.date = date_index;
      it = camera_of_size.emplace(key, static_cast<int>(block.cameras.size())).first;
      block.cameras.push_back(cam);
    }
    im.camera = it->second;
  }
  return block;
}

void ProgressiveImplicitRegistration::matchPairs(ImageBlock& block, const std::vector<std::pair<int, int>>& pairs,
                                                 DateSummary* summary) const {
  std::vector<FeatureMatches> matches(pairs.size());
  std::vector<int> todo;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto it = match_cache_.find({block.images[pairs[k].first].path, block.images[pairs[k].second].path});
    if (it != match_cache_.end()) matches[k] = it->second;
    else todo.push_back(static_cast<int>(k));
  }
  // One kd-tree index per image, shared by all its pairs (an image is in ~2 x neighbours pairs).
  std::vector<std::unique_ptr<DescriptorIndex>> index(block.images.size());
  if (options_.matching.matcher == DescriptorMatcher::Approximate) {
    std::vector<char> needed(block.images.size(), 0);
    for (int k : todo) needed[pairs[k].first] = needed[pairs[k].second] = 1;
    std::vector<int> indexed;
    for (int i = 0; i < static_cast<int>(needed.size()); ++i)
      if (needed[i]) indexed.push_back(i);
    parallelForEach(
        indexed.size(), 1, options_.num_threads,
        [&](int t) {
          const int i = indexed[t];
          index[i] = std::make_unique<DescriptorIndex>(block.images[i].features, options_.matching.kd_trees);
        },
        options_.progress, "descriptor indices");
  }
  parallelForEach(
      todo.size(), 1, options_.num_threads,
      [&](int t) {
        const int k = todo[t];
        const int ia = pairs[k].first, ib = pairs[k].second;
        const ImageFeatures& a = block.images[ia].features;
        const ImageFeatures& b = block.images[ib].features;
        const FeatureMatches candidates = index[ia] ? matchDescriptors(a, *index[ia], b, *index[ib], options_.matching)
                                                    : matchDescriptors(a, b, options_.matching);
        matches[k] = verifyMatches(a, b, candidates, options_.matching);
      },
      options_.progress, "matching");
  for (int k : todo) match_cache_[{block.images[pairs[k].first].path, block.images[pairs[k].second].path}] = matches[k];
  block.pairs.clear();
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (!matches[k].empty()) block.pairs.push_back({pairs[k].first, pairs[k].second, std::move(matches[k])});
  summary->pairs_tried += static_cast<int>(pairs.size());
  summary->pairs_matched += static_cast<int>(block.pairs.size());
}

namespace {

std::vector<Eigen::Vector3d> priorCentres(const ImageBlock& block, const std::vector<int>& images) {
  std::vector<Eigen::Vector3d> c;
  for (int i : images) c.push_back(block.images[i].prior.valid ? block.images[i].prior.centre : Eigen::Vector3d::Zero());
  return c;
}

std::vector<int> imagesOfDate(const ImageBlock& block, int date) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(block.images.size()); ++i)
    if (block.images[i].date == date) out.push_back(i);
  return out;
}

void addPairs(const std::vector<std::pair<int, int>>& local, const std::vector<int>& map_a, const std::vector<int>& map_b,
              std::vector<std::pair<int, int>>* out) {
  for (const auto& [a, b] : local) out->emplace_back(map_a[a], map_b[b]);
}

// The fixed date's own tracks as pairs of its images, in \p block's numbering (\p block_index of each of
// its images, -1 when left out): a cross-date tie point then carries every observation the fixed date has
// of it, not only those of the images a new image matched directly, and is placed by the fixed date as
// well as the joint adjustment places it.
void addFixedTracks(const ImageBlock& fixed, const std::vector<int>& block_index, ImageBlock* block) {
  std::map<std::pair<int, int>, FeatureMatches> pairs;
  for (const auto& p : fixed.points) {
    const Observation* first = nullptr;
    for (const auto& o : p.observations) {
      if (block_index[o.image] < 0) continue;
      if (!first) first = &o;
      else pairs[{block_index[first->image], block_index[o.image]}].emplace_back(first->feature, o.feature);
    }
  }
  for (auto& [ab, matches] : pairs) block->pairs.push_back({ab.first, ab.second, std::move(matches)});
}

// The free network onto the GPS: a robust similarity from the registered centres to their priors.
void putOnGps(ImageBlock& block, DateSummary* summary) {
  std::vector<Eigen::Vector3d> from, to;
  std::vector<double> sigmas;
  for (const auto& im : block.images)
    if (im.registered && im.prior.valid) {
      from.push_back(im.pose.centre());
      to.push_back(im.prior.centre);
      sigmas.push_back(im.prior.sigma_m);
    }
  if (from.size() < 3)
    throw Error("date " + summary->name + ": only " + std::to_string(from.size()) +
                " registered images have a GPS position; at least 3 are needed to place the block");
  std::nth_element(sigmas.begin(), sigmas.begin() + sigmas.size() / 2, sigmas.end());
  const RobustSimilarity fit = estimateRobustSimilarity(from, to, 3.0 * sigmas[sigmas.size() / 2]);
  if (!fit.valid) throw Error("date " + summary->name + ": the camera centres and the GPS positions do not agree");
  applySimilarity(fit.transform, &block);
  summary->gps_inliers = fit.inlier_count;
  summary->gps_rmse_m = fit.inlier_rmse;
  std::vector<Eigen::Vector3d> kept;
  for (std::size_t i = 0; i < to.size(); ++i)
    if (fit.inliers[i]) kept.push_back(to[i]);
  summary->datum_rotation_sigma_deg = weakestRotationSigmaDegrees(kept, sigmas[sigmas.size() / 2]);
}

// Why the images of \p date are not registered, one "name: note" each, for the error of a date that
// registered none.
std::string unregisteredReasons(const ImageBlock& block, int date) {
  std::string s;
  for (const auto& im : block.images)
    if (im.date == date && !im.registered) s += "\n  " + im.name + ": " + (im.note.empty() ? "no reason recorded" : im.note);
  return s;
}

void finishSummary(const ImageBlock& block, int date, const ReconstructionSummary& rec, DateSummary* summary) {
  summary->images_registered = block.registeredCount(date);
  summary->initial_pairs_tried = rec.initial_pairs_tried;
  summary->failed_adjustments += rec.failed_adjustments;
  summary->linear_solver_failures += rec.linear_solver_failures;
  summary->observations_rejected += rec.observations_rejected;
  summary->reconstruction = rec.FullReport();
  summary->adjustment = rec.final_adjustment.FullReport();
  summary->cross_date_points.clear();
  for (const auto& p : block.points) {
    if (!p.triangulated) continue;
    bool here = false, other = false;
    for (const auto& o : p.observations) {
      const auto& im = block.images[o.image];
      if (!im.registered) continue;
      (im.date == date ? here : other) = true;
    }
    if (here && other) summary->cross_date_points.push_back(p.position);
  }
  summary->cross_date_tie_points = static_cast<int>(summary->cross_date_points.size());
}

// The previous date's camera (index below \p camera_offset) that \p camera may be: the same image size
// and a focal length within 5%; -1 when none.
int previousCamera(const ImageBlock& block, int camera, int camera_offset) {
  const CameraIntrinsics& mine = block.cameras[camera].intrinsics;
  for (int c = 0; c < camera_offset; ++c) {
    const CameraIntrinsics& theirs = block.cameras[c].intrinsics;
    if (theirs.width == mine.width && theirs.height == mine.height && std::abs(mine.focal() / theirs.focal() - 1.0) < 0.05)
      return c;
  }
  return -1;
}

// Reprojection RMSE of the observations in images not held fixed (the new date's), working pixels.
double freeImagesRmse(const ImageBlock& block) {
  double sum = 0.0;
  long n = 0;
  for (const auto& p : block.points) {
    if (!p.triangulated) continue;
    for (const auto& o : p.observations) {
      const BlockImage& im = block.images[o.image];
      if (!im.registered || im.fixed) continue;
      const double e = block.reprojectionError(o, p.position);
      sum += e * e;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

}  // namespace

std::string ProgressiveImplicitRegistration::adoptPreviousCalibration(ImageBlock& block, int camera_offset,
                                                                      ReconstructionSummary* rec) const {
  std::vector<int> camera_of;
  std::vector<CameraPose> poses;
  for (const auto& im : block.images) {
    camera_of.push_back(im.camera);
    poses.push_back(im.pose);
  }
  const std::vector<TiePoint> points = block.points;
  const double own = freeImagesRmse(block);
  int moved = 0;
  for (auto& im : block.images) {
    if (im.fixed || !im.registered) continue;
    const int c = previousCamera(block, im.camera, camera_offset);
    if (c < 0) continue;
    im.camera = c;
    ++moved;
  }
  if (moved == 0) return "calibration: no camera of the previous date matches this date's (image size, focal length)";
  BundleAdjustmentOptions ba = options_.reconstruction.bundle;
  ba.refine_intrinsics = false;
  const BundleAdjustmentSummary adjusted = adjustBundle(block, ba);
  const double shared = freeImagesRmse(block);
  std::ostringstream s;
  s << "calibration: reprojection RMSE " << own << " px with this date's own, " << shared
    << " px with the previous date's";
  if (!adjusted.failed && shared <= own * (1.0 + options_.shared_calibration_tolerance)) {
    refineBlock(block, options_.reconstruction, rec);
    s << ": the previous date's kept (the same camera)";
    return s.str();
  }
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    block.images[i].camera = camera_of[i];
    block.images[i].pose = poses[i];
  }
  block.points = points;
  s << ": this date's own kept (over " << 100.0 * options_.shared_calibration_tolerance << "% more)";
  return s.str();
}

void ProgressiveImplicitRegistration::registerAlone(ImageBlock& block, DateSummary* summary) const {
  std::vector<int> all(block.images.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  std::vector<std::pair<int, int>> pairs;
  addPairs(nearestPairsWithin(priorCentres(block, all), options_.neighbours_within), all, all, &pairs);
  matchPairs(block, pairs, summary);
  buildTracks(block);
  const ReconstructionSummary rec = reconstructIncrementally(block, options_.reconstruction);
  if (rec.images_registered == 0)
    throw Error("date " + summary->name + ": no image could be registered (" + std::to_string(summary->pairs_matched) +
                " of " + std::to_string(summary->pairs_tried) + " candidate pairs matched, " +
                std::to_string(rec.initial_pairs_tried) + " initial pairs tried):" +
                unregisteredReasons(block, block.images.front().date));
  putOnGps(block, summary);
  finishSummary(block, block.images.front().date, rec, summary);
}

void ProgressiveImplicitRegistration::registerAgainstFixed(ImageBlock& fresh, DateSummary* summary) const {
  const ImageBlock& previous = dates_.back();
  const int date = fresh.images.front().date;
  ImageBlock block;
  for (auto cam : previous.cameras) {
    cam.fixed = true;
    block.cameras.push_back(cam);
  }
  std::vector<int> old_images, new_images, old_index(previous.images.size(), -1);
  for (std::size_t i = 0; i < previous.images.size(); ++i) {
    const BlockImage& im = previous.images[i];
    if (!im.registered) continue;
    old_index[i] = static_cast<int>(block.images.size());
    old_images.push_back(old_index[i]);
    block.images.push_back(im);
    block.images.back().fixed = true;
  }
  const int camera_offset = static_cast<int>(block.cameras.size());
  for (auto cam : fresh.cameras) block.cameras.push_back(cam);
  for (auto& im : fresh.images) {
    new_images.push_back(static_cast<int>(block.images.size()));
    block.images.push_back(std::move(im));
    block.images.back().camera += camera_offset;
  }
  if (options_.calibration_sharing == CalibrationSharing::Shared)
    for (int i : new_images) {
      const int c = previousCamera(block, block.images[i].camera, camera_offset);
      if (c >= 0) block.images[i].camera = c;
    }
  std::vector<Eigen::Vector3d> old_centres;
  for (int i : old_images) old_centres.push_back(block.images[i].pose.centre());
  const auto new_centres = priorCentres(block, new_images);
  std::vector<std::pair<int, int>> pairs;
  addPairs(nearestPairsWithin(new_centres, options_.neighbours_within), new_images, new_images, &pairs);
  addPairs(nearestPairsAcross(new_centres, old_centres, options_.neighbours_across), new_images, old_images, &pairs);
  matchPairs(block, pairs, summary);
  addFixedTracks(previous, old_index, &block);
  buildTracks(block);
  std::vector<TiePoint> tracks = block.points;
  const std::vector<BlockCamera> cameras = block.cameras;
  std::vector<CameraPose> poses;
  std::vector<char> registered_before;
  for (const auto& im : block.images) {
    poses.push_back(im.pose);
    registered_before.push_back(im.registered);
  }
  ReconstructionSummary rec = reconstructIncrementally(block, options_.reconstruction);
  // A second consistent set of cross-date tracks (a look-alike of the old site) can have bent the block
  // while it grew, even once its observations are rejected (the focal length trades off against the
  // flying height almost freely): the date is registered again without its links to the fixed date.
  const CrossDateConsensus first = crossDateConsensus(block, tracks, options_.reconstruction.triangulation);
  int cut = 0;
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    if (first.track_set[t] < 0 || first.track_set[t] == first.stable_set) continue;
    for (auto* obs : {&tracks[t].observations, &tracks[t].matched})
      obs->erase(std::remove_if(obs->begin(), obs->end(), [&](const Observation& o) { return block.images[o.image].fixed; }),
                 obs->end());
    ++cut;
  }
  if (cut > 0) {
    block.cameras = cameras;
    for (std::size_t i = 0; i < block.images.size(); ++i) {
      block.images[i].pose = poses[i];
      block.images[i].registered = registered_before[i] != 0;
      if (!block.images[i].fixed) block.images[i].note.clear();
    }
    block.points = tracks;
    summary->observations_rejected += rec.observations_rejected;
    rec = reconstructIncrementally(block, options_.reconstruction);
    summary->checks.messages.push_back("registered again without the fixed date's observations of " +
                                       std::to_string(cut) + " tracks of a second consistent set (" + first.message + ")");
  }
  {
    PoseCheckResult checks = checkPoses(block, tracks, options_.checks, options_.reconstruction);
    checks.messages.insert(checks.messages.begin(), summary->checks.messages.begin(), summary->checks.messages.end());
    summary->checks = std::move(checks);
  }
  if (summary->checks.re_estimated + summary->checks.unregistered > 0) {
    triangulateTracks(block, options_.reconstruction.triangulation);
    refineBlock(block, options_.reconstruction, &rec);
    const PoseCheckResult again = checkPoses(block, tracks, options_.checks, options_.reconstruction);
    summary->checks.merge(again);
    if (again.unregistered + again.re_estimated > 0) {
      triangulateTracks(block, options_.reconstruction.triangulation);
      refineBlock(block, options_.reconstruction, &rec);
    }
  }
  if (options_.calibration_sharing == CalibrationSharing::Auto)
    summary->checks.messages.push_back(adoptPreviousCalibration(block, camera_offset, &rec));
  summary->consensus = crossDateConsensus(block, tracks, options_.reconstruction.triangulation);
  if (!summary->consensus.follows_stable_set)
    for (auto& im : block.images)
      if (im.registered && !im.fixed && im.note.empty()) im.note = "pose in doubt: " + summary->consensus.message;
  const int registered = block.registeredCount(date);
  if (registered == 0)
    throw Error("date " + summary->name + " does not connect to date " + names_.back() + ": 0 of " +
                std::to_string(new_images.size()) + " images registered (" + std::to_string(summary->pairs_matched) +
                " of " + std::to_string(summary->pairs_tried) + " candidate pairs matched, " +
                std::to_string(rec.anchor_points) + " tie points of the fixed date triangulated):" +
                unregisteredReasons(block, date));
  finishSummary(block, date, rec, summary);
  fresh = std::move(block);
}

void ProgressiveImplicitRegistration::registerJointly(ImageBlock& fresh, DateSummary* summary) {
  ImageBlock block;
  for (const ImageBlock& d : dates_) {
    const int cam_offset = static_cast<int>(block.cameras.size());
    for (auto cam : d.cameras) block.cameras.push_back(cam);
    for (auto im : d.images) {
      im.registered = im.fixed = false;
      im.camera += cam_offset;
      im.note.clear();
      block.images.push_back(std::move(im));
    }
  }
  const int cam_offset = static_cast<int>(block.cameras.size());
  for (auto cam : fresh.cameras) block.cameras.push_back(cam);
  for (auto& im : fresh.images) {
    im.camera += cam_offset;
    block.images.push_back(std::move(im));
  }
  const int dates = static_cast<int>(dates_.size()) + 1;
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < dates; ++a) {
    const auto ia = imagesOfDate(block, a);
    addPairs(nearestPairsWithin(priorCentres(block, ia), options_.neighbours_within), ia, ia, &pairs);
    for (int b = 0; b < a; ++b) {
      const auto ib = imagesOfDate(block, b);
      addPairs(nearestPairsAcross(priorCentres(block, ia), priorCentres(block, ib), options_.neighbours_across), ia, ib,
               &pairs);
    }
  }
  matchPairs(block, pairs, summary);
  buildTracks(block);
  const ReconstructionSummary rec = reconstructIncrementally(block, options_.reconstruction);
  if (rec.images_registered == 0) throw Error("joint adjustment: no image could be registered");
  putOnGps(block, summary);
  finishSummary(block, dates - 1, rec, summary);
  for (int d = 0; d + 1 < dates; ++d) dates_[d] = extractDate(block, d);
  fresh = std::move(block);
}

const DateSummary& ProgressiveImplicitRegistration::addDate(const DateInput& date) {
  const auto start = std::chrono::steady_clock::now();
  DateSummary summary;
  summary.name = date.name;
  summary.images_given = static_cast<int>(date.images.size());
  const int index = dateCount();
  ImageBlock block = makeNewDate(date, index);
  if (options_.strategy == RegistrationStrategy::JointAdjustment && index > 0) {
    registerJointly(block, &summary);
  } else if (options_.strategy == RegistrationStrategy::Progressive && index > 0) {
    registerAgainstFixed(block, &summary);
  } else {
    registerAlone(block, &summary);
  }
  ImageBlock model = extractDate(block, index);
  summary.tie_points = static_cast<int>(model.points.size());
  summary.reprojection_rmse_px = model.reprojectionRmse();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  dates_.push_back(std::move(model));
  names_.push_back(date.name);
  summaries_.push_back(std::move(summary));
  return summaries_.back();
}

void ProgressiveImplicitRegistration::addRegisteredDate(const std::string& name, ImageBlock model) {
  std::vector<int> missing;
  int registered = 0;
  for (int i = 0; i < static_cast<int>(model.images.size()); ++i) {
    auto& im = model.images[i];
    im.date = dateCount();
    registered += im.registered ? 1 : 0;
    if (im.features.size() == 0) missing.push_back(i);
  }
  if (registered == 0) throw Error("date " + name + ": the given model has no registered image");
  for (auto& cam : model.cameras) cam.date = dateCount();
  extractFeatures(model, missing);
  // The stored calibration is at the original size: bring it to the working size of the new features.
  for (int i : missing) {
    const auto& f = model.images[i].features;
    CameraIntrinsics& c = model.cameras[model.images[i].camera].intrinsics;
    if (c.width == f.width && c.height == f.height) continue;
    const double s = static_cast<double>(c.width) / f.width;
    c.params[CameraIntrinsics::kFocal] /= s;
    c.params[CameraIntrinsics::kCx] = (c.params[CameraIntrinsics::kCx] + 0.5) / s - 0.5;
    c.params[CameraIntrinsics::kCy] = (c.params[CameraIntrinsics::kCy] + 0.5) / s - 0.5;
    c.width = f.width;
    c.height = f.height;
    c.scale_to_original = s * c.scale_to_original;
  }
  // A COLMAP model's tie points refer to its own keypoints, not to ours: the next date is tied through
  // new matches, so they are not carried over.
  model.points.clear();
  model.pairs.clear();
  DateSummary summary;
  summary.name = name;
  summary.images_given = static_cast<int>(model.images.size());
  summary.images_registered = registered;
  summary.reconstruction = "imported, held fixed";
  dates_.push_back(std::move(model));
  names_.push_back(name);
  summaries_.push_back(std::move(summary));
}

ImageBlock extractDate(const ImageBlock& block, int date) {
  ImageBlock out;
  std::vector<int> image_map(block.images.size(), -1), camera_map(block.cameras.size(), -1);
  for (std::size_t i = 0; i < block.images.size(); ++i) {
    const BlockImage& im = block.images[i];
    if (im.date != date) continue;
    if (camera_map[im.camera] < 0) {
      camera_map[im.camera] = static_cast<int>(out.cameras.size());
      out.cameras.push_back(block.cameras[im.camera]);
      out.cameras.back().fixed = false;
    }
    image_map[i] = static_cast<int>(out.images.size());
    out.images.push_back(im);
    out.images.back().camera = camera_map[im.camera];
    out.images.back().fixed = false;
  }
  for (const auto& p : block.points) {
    if (!p.triangulated) continue;
    TiePoint q;
    q.position = p.position;
    q.triangulated = true;
    for (const auto& o : p.observations)
      if (image_map[o.image] >= 0 && block.images[o.image].registered) q.observations.push_back({image_map[o.image], o.feature});
    if (q.observations.size() >= 2) out.points.push_back(std::move(q));
  }
  return out;
}

}  // namespace volchange::registration
