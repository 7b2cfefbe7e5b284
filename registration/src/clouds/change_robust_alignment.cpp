#include <volchange/registration/change_robust_alignment.h>

#include "clouds/changed_space.h"
#include "clouds/precision_check.h"
#include "clouds/voxel_sampling.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

namespace volchange::registration {

namespace {

constexpr std::size_t kMinPoints = 100;
/// The change detector runs on thinned copies: a point verdict every couple of spacings, grown by
/// change_reach, says which space to leave out as well as one per input point would.
constexpr std::size_t kDetectionPoints = 300000;
constexpr double kChangeCellSpacings = 8.0;
constexpr double kChangeReachSpacings = 2.0;
/// Iterations of each competing motion's fit before they are compared (the chosen one then goes on).
constexpr int kCompareIterations = 30;
constexpr std::size_t kScoutSamples = 10000;
constexpr std::size_t kScoutPlanes = 60000;
/// Motions explaining at least this share of what the best explains, at one voxel's scale, are
/// finished and compared at the noise's scale; the rest are out of the running.
constexpr double kContenderShare = 0.75;
/// The noise's scale for that comparison, in residual sigmas of the best fit (Tukey's 95 % efficiency
/// constant: what the fit itself counts as explained).
constexpr double kAgreementSigmas = 4.685;

void requireUsable(const PointCloud& cloud, const char* which) {
  if (cloud.empty()) throw Error(std::string("align: the ") + which + " cloud is empty");
  if (cloud.size() < kMinPoints)
    throw Error(std::string("align: the ") + which + " cloud has " + std::to_string(cloud.size()) +
                " points; at least " + std::to_string(kMinPoints) + " are needed");
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (!cloud.points[i].allFinite())
      throw Error(std::string("align: the ") + which + " cloud: point " + std::to_string(i) +
                  " has a non-finite coordinate");
  if (!cloud.shift.allFinite()) throw Error(std::string("align: the ") + which + " cloud has a non-finite shift");
}

/// Largest distance between where \p a and \p b put a corner of the box [lo, hi].
double largestDisagreement(const SimilarityTransform& a, const SimilarityTransform& b, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi) {
  double d = 0.0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    d = std::max(d, (a(p) - b(p)).norm());
  }
  return d;
}

/// The largest rotation standard deviation of \p covariance (rotation in radians, translation in m)
/// carried to the box of half-extent \p half (each axis' lever the box's half-diagonal across it), over
/// the largest translation standard deviation.
double rotationLever(const Eigen::Matrix<double, 6, 6>& covariance, const Eigen::Vector3d& half) {
  double lever = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double arm = std::hypot(half((i + 1) % 3), half((i + 2) % 3));
    lever = std::max(lever, std::sqrt(std::max(0.0, covariance(i, i))) * arm);
  }
  const double shift = std::sqrt(std::max({covariance(3, 3), covariance(4, 4), covariance(5, 5), 1e-30}));
  return lever / shift;
}

std::vector<Eigen::Vector3f> moved(const std::vector<Eigen::Vector3f>& points, const SimilarityTransform& t) {
  std::vector<Eigen::Vector3f> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = t(points[i].cast<double>()).cast<float>();
  return out;
}

std::vector<Eigen::Vector3f> thinned(const std::vector<Eigen::Vector3f>& points, double spacing) {
  const double voxel = detail::voxelForCount(points, kDetectionPoints, std::max(spacing, 1e-4));
  std::vector<Eigen::Vector3f> out;
  for (std::size_t i : detail::voxelRepresentatives(points, voxel)) out.push_back(points[i]);
  return out;
}

}  // namespace

bool AlignmentOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(max_offset >= 0.0)) return fail("max_offset must be >= 0 (0: unbounded)");
  if (!(change_cell >= 0.0)) return fail("change_cell must be >= 0 (0: from the point spacing)");
  if (!(change_reach >= 0.0)) return fail("change_reach must be >= 0 (0: from the point spacing)");
  if (max_rounds < 1) return fail("max_rounds must be at least 1");
  if (!(round_tolerance > 0.0)) return fail("round_tolerance must be positive");
  if (!(min_constraint_ratio >= 0.0 && min_constraint_ratio < 1.0)) return fail("min_constraint_ratio must be in [0, 1)");
  if (searches < 1) return fail("searches must be at least 1");
  if (threads < 0) return fail("threads must be >= 0 (0: all cores)");
  if (hypotheses < 1) return fail("hypotheses must be at least 1");
  if (!(ambiguity_ratio > 0.0 && ambiguity_ratio <= 1.0)) return fail("ambiguity_ratio must be in (0, 1]");
  if (!(max_precision_inflation >= 1.0)) return fail("max_precision_inflation must be at least 1");
  if (initial && !initial->matrix().allFinite()) return fail("initial must be finite");
  std::string why;
  if (!coarse_options.IsValid(&why)) return fail("coarse: " + why);
  if (!fine_options.IsValid(&why)) return fail("fine: " + why);
  return true;
}

namespace {

/// How far \p t moves the point \p p: the size of a motion, for prefer_small_motion and the prior.
double motionAt(const SimilarityTransform& t, const SimilarityTransform& from, const Eigen::Vector3d& p) {
  return (t(p) - from(p)).norm();
}

/// The starting motions: every search's finalists (best overlap first, a few per search) and the prior.
/// \p first_summary: the summary of the first search that ran.
std::vector<SimilarityTransform> startingMotions(const AlignmentOptions& o, const std::vector<Eigen::Vector3f>& reference,
                                                 const std::vector<Eigen::Vector3f>& target,
                                                 const std::optional<SimilarityTransform>& prior,
                                                 std::vector<CoarseAlignment::Summary>& summaries) {
  std::vector<SimilarityTransform> starts;
  if (prior) starts.push_back(*prior);
  if (!o.coarse) {
    if (!prior) starts.push_back(SimilarityTransform{});
    return starts;
  }
  std::vector<std::vector<CoarseAlignment::Hypothesis>> found;
  std::string first_error;
  static constexpr double kRadiusSteps[] = {1.0, 1.6};
  for (int k = 0; k < o.searches; ++k) {
    CoarseAlignment coarse;
    CoarseAlignment::Options co = o.coarse_options;
    co.model = o.model;
    co.max_offset = o.max_offset;
    co.progress = o.progress;
    co.seed = o.coarse_options.seed + std::uint32_t(k);
    co.threads = o.threads;
    co.feature_radius_voxels *= kRadiusSteps[k % 2];
    coarse.setOptions(co);
    try {
      CoarseAlignment::Result c = coarse.compute(reference, target);
      summaries.push_back(c.summary);
      found.push_back(std::move(c.hypotheses));
    } catch (const Error& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  if (found.empty() && !prior) throw Error("align: " + first_error);
  // Round robin over the searches, so that each search's best come before any search's also-rans.
  for (std::size_t rank = 0;; ++rank) {
    bool any = false;
    for (const auto& f : found)
      if (rank < f.size()) {
        any = true;
        starts.push_back(f[rank].transform);
      }
    if (!any) break;
  }
  return starts;
}

}  // namespace

AlignmentResult ChangeRobustAlignment::compute() const {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options_.IsValid(&why)) throw Error("align: " + why);
  if (!reference_ || !target_) throw Error("align: setReferenceCloud() and setTargetCloud() must be called first");
  requireUsable(*reference_, "reference");
  requireUsable(*target_, "target");

  AlignmentResult result;
  result.origin = reference_->shift;
  result.model = options_.model;
  const std::vector<Eigen::Vector3f>& reference = reference_->points;
  // The target in the reference's local frame; computed in double, small enough for float after.
  std::vector<Eigen::Vector3f> target(target_->size());
  const Eigen::Vector3d to_reference = target_->shift - reference_->shift;
  for (std::size_t i = 0; i < target.size(); ++i) target[i] = (target_->points[i].cast<double>() + to_reference).cast<float>();

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo, rlo = lo, rhi = -lo;
  for (const auto& p : target) lo = lo.cwiseMin(p.cast<double>()), hi = hi.cwiseMax(p.cast<double>());
  for (const auto& p : reference) rlo = rlo.cwiseMin(p.cast<double>()), rhi = rhi.cwiseMax(p.cast<double>());
  if (options_.max_offset > 0.0) {
    const double gap = (rlo - hi).cwiseMax(lo - rhi).cwiseMax(0.0).norm();
    if (gap > options_.max_offset) {
      std::ostringstream m;
      m << "align: the clouds do not overlap: their bounding boxes are " << gap << " m apart, more than the "
        << "largest offset searched (" << options_.max_offset << " m)";
      throw Error(m.str());
    }
  }
  const Eigen::Vector3d target_centre = 0.5 * (lo + hi);

  RobustPointToPlaneIcp fine;
  RobustPointToPlaneIcp::Options fine_options = options_.fine_options;
  fine_options.model = options_.model;
  fine_options.progress = options_.progress;
  fine_options.threads = options_.threads;
  fine.setOptions(fine_options);
  fine.setReference(reference);
  std::string weakest;
  const double ratio = fine.referenceConstraintRatio(&weakest);
  if (ratio < options_.min_constraint_ratio) {
    std::ostringstream m;
    m << "align: degenerate scene: the reference's surfaces do not constrain the " << weakest
      << " (constraint ratio " << ratio << ", at least " << options_.min_constraint_ratio
      << " needed); a planar or single-surface scene cannot be aligned without control points";
    throw Error(m.str());
  }
  fine.setTarget(target);

  // Every distinct starting motion refined by one robust fit (no change mask yet: the loss alone),
  // then compared by how much of both dates it explains.
  const std::optional<SimilarityTransform> prior =
      options_.initial ? std::optional<SimilarityTransform>(options_.initial->rebased(result.origin, result.origin))
                       : std::nullopt;
  std::vector<CoarseAlignment::Summary> searches;
  const std::vector<SimilarityTransform> starts = startingMotions(options_, reference, target, prior, searches);
  if (!searches.empty()) result.coarse = searches.front();
  // The motions are compared on a scout: the same fit on a quarter of the samples and coarser planes,
  // enough to tell basins apart at the noise's scale; the chosen one is then fitted on everything.
  RobustPointToPlaneIcp::Options scout_options = fine_options;
  scout_options.target_points = std::min(scout_options.target_points, kScoutSamples);
  scout_options.reference_points = std::min(scout_options.reference_points, kScoutPlanes);
  // Basins are told apart on planes of the full size everywhere: planes that stop short of an edge
  // follow small faces, which the final fit wants, but their noise lets a motion turned about a low step
  // (a slab's edge) explain nearly as much as the right one, and the look-alike test then refuses a
  // merely degenerate scene as ambiguous.
  scout_options.min_plane_neighbours = scout_options.plane_neighbours;
  if (scout_options.initial_max_distance <= 0.0 && !searches.empty())
    scout_options.initial_max_distance = 3.0 * searches.front().voxel;
  RobustPointToPlaneIcp scout;
  scout.setOptions(scout_options);
  scout.setReference(reference);
  scout.setTarget(target);
  struct Fitted {
    RobustPointToPlaneIcp::Result fit;
  };
  std::vector<Fitted> fitted;
  std::string first_error;
  const double voxel = searches.empty() ? 0.0 : searches.front().voxel;
  auto same = [&](const SimilarityTransform& a, const SimilarityTransform& b, double within) {
    return largestDisagreement(a, b, lo, hi) < within;
  };
  // The comparison needs each motion in its basin, not polished: a few iterations, at one voxel's scale.
  RobustPointToPlaneIcp::Options compare_options = scout_options;
  compare_options.max_iterations = std::min(compare_options.max_iterations, kCompareIterations);
  scout.setOptions(compare_options);
  std::vector<SimilarityTransform> tried;
  for (const SimilarityTransform& s0 : starts) {
    if (int(fitted.size()) >= options_.hypotheses) break;
    bool seen = false;
    for (const auto& t : tried) seen = seen || same(t, s0, voxel);
    for (const auto& f : fitted) seen = seen || same(f.fit.transform, s0, voxel);
    if (seen) continue;
    tried.push_back(s0);
    reportProgress(options_.progress, "comparing hypotheses", double(tried.size()) / options_.hypotheses);
    try {
      RobustPointToPlaneIcp::Result r = scout.align(s0);
      if (options_.max_offset > 0.0 && motionAt(r.transform, SimilarityTransform{}, target_centre) > options_.max_offset)
        continue;
      bool twin = false;
      for (auto& f : fitted)
        if (same(f.fit.transform, r.transform, std::max(0.05, 0.5 * r.summary.reference_voxel))) {
          twin = true;
          if (r.summary.agreement > f.fit.summary.agreement) f.fit = r;
        }
      if (!twin) fitted.push_back({r});
    } catch (const Error& e) {
      if (first_error.empty()) first_error = e.what();
    }
  }
  if (fitted.empty()) throw Error("align: " + first_error);
  auto by_agreement = [](const Fitted& a, const Fitted& b) { return a.fit.summary.agreement > b.fit.summary.agreement; };
  std::stable_sort(fitted.begin(), fitted.end(), by_agreement);
  // The contenders, finished: a motion left a fraction of a voxel off by the short fit is often the
  // right one still converging, not a rival.
  scout.setOptions(scout_options);
  std::vector<Fitted> contenders;
  for (Fitted& f : fitted) {
    if (f.fit.summary.agreement < kContenderShare * fitted.front().fit.summary.agreement) break;
    if (!f.fit.summary.converged) {
      try {
        f.fit = scout.align(f.fit.transform);
      } catch (const Error&) {
        continue;
      }
    }
    contenders.push_back(f);
  }
  // Rescored at one scale, a few times the best fit's residual sigma: what each explains to the noise.
  double sigma = HUGE_VAL;
  for (const auto& c : contenders) sigma = std::min(sigma, c.fit.summary.sigma);
  RobustPointToPlaneIcp::Options score_options = scout_options;
  score_options.agreement_scale = kAgreementSigmas * sigma;
  scout.setOptions(score_options);
  for (auto& c : contenders) c.fit.summary.agreement = scout.evaluate(c.fit.transform).summary.agreement;
  scout.setOptions(scout_options);
  std::stable_sort(contenders.begin(), contenders.end(), by_agreement);
  // Motions closer than the working voxel are one basin, poorly held or not yet settled: the best of
  // them stands for it, and the fine fit's own checks judge how well it is held. Look-alikes (a bay, a
  // parking row, a window apart) lie metres apart.
  fitted.clear();
  for (const Fitted& c : contenders) {
    bool twin = false;
    for (const Fitted& f : fitted) twin = twin || same(f.fit.transform, c.fit.transform, std::max(0.05, voxel));
    if (!twin) fitted.push_back(c);
  }
  const Eigen::Vector3d centre_global = target_centre + result.origin;
  for (const auto& f : fitted)
    result.candidates.push_back({f.fit.transform.rebased(-result.origin, -result.origin), f.fit.summary.agreement});

  // The chosen motion: the best, unless another explains nearly as much; then a prior decides, or none.
  std::size_t chosen = 0;
  result.decided_by = "agreement";
  std::vector<std::size_t> rivals;
  for (std::size_t k = 1; k < fitted.size(); ++k)
    if (fitted[k].fit.summary.agreement >= options_.ambiguity_ratio * fitted[0].fit.summary.agreement) rivals.push_back(k);
  if (!rivals.empty()) {
    if (prior || options_.prefer_small_motion) {
      const SimilarityTransform from = prior ? *prior : SimilarityTransform{};
      rivals.push_back(0);
      for (std::size_t k : rivals)
        if (motionAt(fitted[k].fit.transform, from, target_centre) < motionAt(fitted[chosen].fit.transform, from, target_centre))
          chosen = k;
      result.decided_by = prior ? "initial" : "prefer-small-motion";
    } else {
      const std::size_t k = rivals.front();
      std::ostringstream m;
      m.precision(3);
      m << "align: ambiguous: two different motions explain the scene nearly equally (the site repeats itself: "
        << "a bay grid, parking rows, repeated windows, or a symmetric layout): 1) "
        << result.candidates[0].describe(centre_global) << "; 2) " << result.candidates[k].describe(centre_global)
        << " (" << 100.0 * fitted[k].fit.summary.agreement / fitted[0].fit.summary.agreement << "% of the first's; "
        << "they differ by " << largestDisagreement(fitted[0].fit.transform, fitted[k].fit.transform, lo, hi)
        << " m). Decide with --prefer-small-motion, --max-offset, or --initial (a known transform)";
      throw AmbiguousAlignment(m.str(), {result.candidates[0], result.candidates[k]});
    }
  }

  // Rounds of change detection and refit on the chosen motion, the first (the loss alone) finished.
  if (fine_options.initial_max_distance <= 0.0)
    fine_options.initial_max_distance = 2.0 * fitted[chosen].fit.summary.reference_voxel + 6.0 * fitted[chosen].fit.summary.sigma;
  fine.setOptions(fine_options);
  RobustPointToPlaneIcp::Result last = fine.align(fitted[chosen].fit.transform);
  SimilarityTransform current = last.transform;
  result.fine.push_back(last.summary);
  result.rounds = 1;
  result.converged = !options_.detect_change;
  const double spacing = detail::medianSpacing(reference, options_.threads);
  const double cell = options_.change_cell > 0.0 ? options_.change_cell : kChangeCellSpacings * spacing;
  std::optional<detail::ChangedSpace> changed;
  if (options_.detect_change) {
    // Round 0 relied on the robust loss alone; each later round first asks the change detector which
    // space changed under the current transform, then refits without it.
    const std::vector<Eigen::Vector3f> reference_thin = thinned(reference, spacing);
    const std::vector<Eigen::Vector3f> target_thin = thinned(target, spacing);
    const double reach = options_.change_reach > 0.0
                             ? options_.change_reach
                             : kChangeReachSpacings *
                                   std::max(spacing, detail::medianSpacing(reference_thin, options_.threads));
    int unsettled_rounds = 0;
    for (int round = 1; round < options_.max_rounds + 1; ++round) {
      reportProgress(options_.progress, "change-robust alignment", double(round) / (options_.max_rounds + 1));
      changed = detail::ChangedSpace::detect(reference_thin, moved(target_thin, current), cell, reach, options_.threads,
                                             options_.progress);
      // Later rounds start close: tighten the first correspondence gate to what the fit left.
      fine_options.initial_max_distance = 2.0 * last.summary.reference_voxel + 6.0 * last.summary.sigma;
      fine.setOptions(fine_options);
      last = fine.align(current, [&](const Eigen::Vector3d& p) { return changed->contains(p); });
      result.fine.push_back(last.summary);
      // A round starts where the last one ended: a fit that still moves at its iteration limit twice in a
      // row slides along what the stable surfaces leave free, however well their planes seem to hold it (a
      // single such round happens on well-held scenes too, while the changed space settles).
      unsettled_rounds = last.summary.converged ? 0 : unsettled_rounds + 1;
      if (unsettled_rounds == 2) {
        const Eigen::Matrix<double, 6, 1>& sd = last.summary.predicted_deviation;
        std::ostringstream m;
        m << "align: degenerate scene: the fit on the stable surfaces does not settle (still moving after "
          << last.summary.iterations << " iterations in rounds " << round - 1 << " and " << round
          << "); at the residuals' scale they would leave standard deviations of x " << 1e3 * sd(3) << ", y "
          << 1e3 * sd(4) << ", z " << 1e3 * sd(5) << " mm, roll " << sd(0) << ", pitch " << sd(1) << ", yaw " << sd(2)
          << " deg";
        throw Error(m.str());
      }
      ++result.rounds;
      const double motion = largestDisagreement(current, last.transform, lo, hi);
      current = last.transform;
      if (motion < options_.round_tolerance) {
        result.converged = true;
        break;
      }
      // Still moving when the rounds run out: each refit's mask lets the fit slide a little further
      // along what the stable surfaces barely hold (on the demolition crop where only a slab's edge
      // fixes the yaw, 0.18 deg off with a reported sd of 0.014), so no round's precision is the answer's.
      if (round == options_.max_rounds) {
        const Eigen::Matrix<double, 6, 1>& sd = last.summary.predicted_deviation;
        std::ostringstream m;
        m << "align: degenerate scene: the rounds of change detection and refit do not settle (the last of "
          << options_.max_rounds << " still moved the target by " << 1e3 * motion << " mm, more than "
          << 1e3 * options_.round_tolerance << " mm); at the residuals' scale the stable surfaces would leave "
          << "standard deviations of x " << 1e3 * sd(3) << ", y " << 1e3 * sd(4) << ", z " << 1e3 * sd(5)
          << " mm, roll " << sd(0) << ", pitch " << sd(1) << ", yaw " << sd(2) << " deg";
        throw Error(m.str());
      }
    }
  }

  // Is the rotation the weak link? Its predicted deviation carried to the stable space's extent against
  // the translation's: both shrink alike with samples, so a denser fit (below) brings the rotation's
  // share at the site's edge down to what the translation already leaves.
  result.fine_samples = fine_options.target_points;
  result.rotation_lever = rotationLever(last.summary.covariance, 0.5 * (hi - lo));
  auto stable_space = [&](const Eigen::Vector3d& p) { return changed && changed->contains(p); };
  Eigen::Matrix<double, 6, 1> inflation = Eigen::Matrix<double, 6, 1>::Ones();
  if (options_.check_precision) {
    reportProgress(options_.progress, "checking the precision on parts", 0.0);
    // The changed space grown by the detector's own resolution (one cell): where its edge could as well be.
    RobustPointToPlaneIcp::Exclusion grown;
    if (changed && !changed->empty())
      grown = [&](const Eigen::Vector3d& p) { return changed->within(p, changed->radius() + cell); };
    const detail::PrecisionCheck check = detail::checkPrecision(fine, last, stable_space, grown);
    result.precision_parts = check.parts;
    result.precision_sectors = check.sectors;
    result.precision_inflation = check.inflation;
    result.precision_mask = check.mask;
    inflation = check.inflation;
    // An unchecked precision is not an honest one: on the demolition crop where only a slab's edge fixes
    // the yaw, 1 of 6 parts and 1 of 8 sectors settled and the fit was accepted 0.1-0.3 deg off.
    if (check.unchecked()) {
      Eigen::Matrix<double, 6, 1> sd = last.summary.covariance.diagonal().cwiseSqrt().cwiseProduct(check.inflation);
      sd.head<3>() *= 180.0 / M_PI;
      std::ostringstream m;
      m << "align: degenerate scene: fitted alone, " << check.parts << " of the stable space's disjoint parts "
        << "(halves, quadrants) and " << check.sectors << " of its leave-one-sector-out fits settle (at least "
        << detail::PrecisionCheck::kMinSettled << " needed to check the precision): the motion hangs on a few "
        << "places; the fit would leave standard deviations of x " << 1e3 * sd(3) << ", y " << 1e3 * sd(4)
        << ", z " << 1e3 * sd(5) << " mm, roll " << sd(0) << ", pitch " << sd(1) << ", yaw " << sd(2) << " deg";
      throw Error(m.str());
    }
    if (check.inflation.maxCoeff() > options_.max_precision_inflation) {
      const char* names[] = {"roll", "pitch", "yaw", "x", "y", "z"};
      int worst = 0;
      check.inflation.maxCoeff(&worst);
      std::ostringstream m;
      m << "align: the parts of the stable space disagree: fitted alone, " << check.parts << " disjoint parts "
        << "(halves, quadrants) depart from the whole's fit by up to " << check.inflation(worst)
        << " times what their precision allows (in " << names[worst] << ", at most " << options_.max_precision_inflation
        << " accepted; the jackknife over " << check.sectors << " sectors: " << check.jackknife(worst)
        << "; the changed space grown by a cell moves it by " << check.mask(worst)
        << "): the scene does not fix one rigid motion (a wrong match, or a deformed date)";
      throw Error(m.str());
    }
  }
  // What the check found beyond the base fit's prediction: a floor (radians, metres) that more samples
  // leave, carried into the variance; the rest is the prediction, of the denser fit when there is one.
  Eigen::Matrix<double, 6, 1> floor_var =
      (inflation.cwiseAbs2().array() - 1.0).cwiseMax(0.0).matrix().cwiseProduct(last.summary.covariance.diagonal());
  const std::size_t dense_samples = std::size_t(std::min<double>(
      double(options_.max_fine_samples), double(fine_options.target_points) * std::pow(result.rotation_lever, 2)));
  if (result.rotation_lever > 1.0 && dense_samples > fine_options.target_points) {
    reportProgress(options_.progress, "refitting the rotation on more samples", 0.0);
    RobustPointToPlaneIcp::Options dense_options = fine_options;
    dense_options.target_points = dense_samples;
    fine.setOptions(dense_options);
    fine.resample(reference, target);
    const RobustPointToPlaneIcp::Result dense = fine.align(current, stable_space);
    // A denser fit that still moves at its limit from the settled answer slides where the base one held:
    // the checked base fit stands.
    if (dense.summary.converged) {
      const Eigen::Matrix<double, 6, 6> base_about =
          detail::covarianceAbout(last.summary.covariance, last.summary.covariance_centre, dense.summary.covariance_centre);
      floor_var = (inflation.cwiseAbs2().array() - 1.0).cwiseMax(0.0).matrix().cwiseProduct(base_about.diagonal());
      last = dense;
      current = dense.transform;
      result.fine.push_back(dense.summary);
      result.fine_samples = dense_samples;
    }
  }
  result.transform = current;
  result.rms = last.summary.rms;
  result.sigma = last.summary.sigma;
  result.fraction_used = double(last.summary.used) / double(std::max<std::size_t>(1, last.summary.samples));
  result.changed_fraction = double(last.summary.excluded) / double(std::max<std::size_t>(1, last.summary.samples));
  for (const auto& f : result.fine) result.fine_iterations += f.iterations;
  result.deviation_centre = last.summary.covariance_centre;
  result.standard_deviation = (last.summary.covariance.diagonal() + floor_var).cwiseSqrt();
  result.standard_deviation.head<3>() *= 180.0 / M_PI;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reportProgress(options_.progress, "change-robust alignment", 1.0);
  return result;
}

std::string AlignmentCandidate::describe(const Eigen::Vector3d& centre) const {
  std::ostringstream s;
  s.precision(4);
  const Eigen::Vector3d t = global(centre) - centre, e = global.eulerAnglesDegrees();
  s << "translation (" << t.x() << ", " << t.y() << ", " << t.z() << ") m, rotation (" << e.x() << ", " << e.y() << ", "
    << e.z() << ") deg, explains " << 100.0 * agreement << "%";
  return s.str();
}

AlignmentResult alignToReference(const PointCloud& reference, const PointCloud& target,
                                 const AlignmentOptions& options) {
  ChangeRobustAlignment a;
  a.setOptions(options);
  a.setReferenceCloud(reference);
  a.setTargetCloud(target);
  return a.compute();
}

PointCloud applyTransform(const PointCloud& cloud, const SimilarityTransform& global, const Eigen::Vector3d& new_shift) {
  PointCloud out = cloud;
  // Both big terms are cancelled in double before the result becomes a float.
  const SimilarityTransform local = global.rebased(cloud.shift, new_shift);
  for (auto& p : out.points) p = local(p.cast<double>()).cast<float>();
  out.shift = new_shift;
  for (const auto& names : {std::array<const char*, 3>{"nx", "ny", "nz"},
                            std::array<const char*, 3>{"normal_x", "normal_y", "normal_z"}}) {
    ScalarField *x = out.field(names[0]), *y = out.field(names[1]), *z = out.field(names[2]);
    if (!x || !y || !z) continue;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Eigen::Vector3d n = global.rotation * Eigen::Vector3d(x->values[i], y->values[i], z->values[i]);
      x->values[i] = n.x(), y->values[i] = n.y(), z->values[i] = n.z();
    }
  }
  return out;
}

PointCloud applyAlignment(const PointCloud& target, const AlignmentResult& alignment) {
  return applyTransform(target, alignment.global(), alignment.origin);
}

std::string AlignmentResult::BriefReport() const {
  std::ostringstream s;
  const Eigen::Vector3d e = transform.eulerAnglesDegrees();
  s << "aligned (" << transformModelName(model) << "): translation " << transform.translation.transpose()
    << " m, rotation " << e.transpose() << " deg, scale " << transform.scale << ", rms " << rms << " m on "
    << 100.0 * fraction_used << "% of the samples, " << rounds << " rounds, sd x/y/z " << 1e3 * standard_deviation(3)
    << "/" << 1e3 * standard_deviation(4) << "/" << 1e3 * standard_deviation(5) << " mm, yaw " << standard_deviation(2)
    << " deg, " << candidates.size() << " motions compared, " << seconds << " s";
  return s.str();
}

std::string AlignmentResult::FullReport() const {
  std::ostringstream s;
  s.precision(10);
  const Eigen::Vector3d e = transform.eulerAnglesDegrees();
  s << "Change-robust alignment (" << transformModelName(model) << ")\n"
    << "  origin (reference shift) " << origin.transpose() << "\n"
    << "  translation              " << transform.translation.transpose() << " m\n"
    << "  rotation roll/pitch/yaw  " << e.transpose() << " deg (angle " << transform.rotationAngleDegrees() << ")\n"
    << "  scale                    " << transform.scale << "\n"
    << "  rms on stable samples    " << rms << " m (robust sigma " << sigma << " m)\n"
    << "  samples used             " << 100.0 * fraction_used << " %, in changed space " << 100.0 * changed_fraction
    << " %\n"
    << "  rounds                   " << rounds << (converged ? " (converged)" : " (round limit)") << ", "
    << fine_iterations << " ICP iterations\n"
    << "  standard deviation       x " << 1e3 * standard_deviation(3) << ", y " << 1e3 * standard_deviation(4)
    << ", z " << 1e3 * standard_deviation(5) << " mm; roll " << standard_deviation(0) << ", pitch "
    << standard_deviation(1) << ", yaw " << standard_deviation(2) << " deg (about " << deviation_centre.transpose()
    << "; widened by " << precision_inflation.transpose() << " after " << precision_parts << " parts, "
    << precision_sectors << " sectors and the mask grown by a cell, " << precision_mask.transpose() << ")\n"
    << "  fine samples             " << fine_samples << " a date (rotation's deviation at the extent over the "
    << "translation's: " << rotation_lever << ")\n"
    << "  time                     " << seconds << " s\n";
  const Eigen::Vector3d centre = origin + deviation_centre;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    s << "motion " << i + 1 << ": " << candidates[i].describe(centre) << "\n";
  s << "chosen by " << decided_by << "\n";
  if (coarse.voxel > 0.0) s << coarse.FullReport();
  for (std::size_t i = 0; i < fine.size(); ++i) s << "round " << i << ": " << fine[i].BriefReport() << "\n";
  return s.str();
}

}  // namespace volchange::registration
