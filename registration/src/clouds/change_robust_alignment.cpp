#include <volchange/registration/change_robust_alignment.h>

#include "clouds/changed_space.h"
#include "clouds/voxel_sampling.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

namespace volchange::registration {

namespace {

constexpr std::size_t kMinPoints = 100;
/// The change detector runs on thinned copies: a point verdict every couple of spacings, grown by
/// change_reach, says which space to leave out as well as one per input point would.
constexpr std::size_t kDetectionPoints = 300000;
constexpr double kChangeCellSpacings = 8.0;
constexpr double kChangeReachSpacings = 2.0;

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
  std::string why;
  if (!coarse_options.IsValid(&why)) return fail("coarse: " + why);
  if (!fine_options.IsValid(&why)) return fail("fine: " + why);
  return true;
}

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

  RobustPointToPlaneIcp fine;
  RobustPointToPlaneIcp::Options fine_options = options_.fine_options;
  fine_options.model = options_.model;
  fine_options.progress = options_.progress;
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

  SimilarityTransform current;
  if (options_.coarse) {
    CoarseAlignment coarse;
    CoarseAlignment::Options coarse_options = options_.coarse_options;
    coarse_options.model = options_.model;
    coarse_options.max_offset = options_.max_offset;
    coarse_options.progress = options_.progress;
    coarse.setOptions(coarse_options);
    const CoarseAlignment::Result c = coarse.compute(reference, target);
    result.coarse = c.summary;
    current = c.transform;
    if (fine_options.initial_max_distance <= 0.0) {
      fine_options.initial_max_distance = 3.0 * c.summary.voxel;
      fine.setOptions(fine_options);
    }
  }

  // Round 0 relies on the robust loss alone; each later round first asks the change detector which
  // space changed under the current transform, then refits without it.
  const double spacing = detail::medianSpacing(reference);
  const double cell = options_.change_cell > 0.0 ? options_.change_cell : kChangeCellSpacings * spacing;
  const std::vector<Eigen::Vector3f> reference_thin = options_.detect_change ? thinned(reference, spacing)
                                                                             : std::vector<Eigen::Vector3f>();
  const std::vector<Eigen::Vector3f> target_thin = options_.detect_change ? thinned(target, spacing)
                                                                          : std::vector<Eigen::Vector3f>();
  const double reach = options_.change_reach > 0.0
                          ? options_.change_reach
                          : kChangeReachSpacings * std::max(spacing, detail::medianSpacing(reference_thin));
  RobustPointToPlaneIcp::Result last = fine.align(target, current);
  result.fine.push_back(last.summary);
  current = last.transform;
  result.rounds = 1;
  result.converged = !options_.detect_change;
  if (options_.detect_change) {
    int unsettled_rounds = 0;
    // Later rounds start close: tighten the first correspondence gate to what the fit left.
    for (int round = 1; round < options_.max_rounds + 1; ++round) {
      reportProgress(options_.progress, "change-robust alignment", double(round) / (options_.max_rounds + 1));
      const detail::ChangedSpace changed =
          detail::ChangedSpace::detect(reference_thin, moved(target_thin, current), cell, reach, options_.progress);
      fine_options.initial_max_distance = 2.0 * last.summary.reference_voxel + 6.0 * last.summary.sigma;
      fine.setOptions(fine_options);
      last = fine.align(target, current, [&](const Eigen::Vector3d& p) { return changed.contains(p); });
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
    }
  }

  result.transform = current;
  result.rms = last.summary.rms;
  result.sigma = last.summary.sigma;
  result.fraction_used = double(last.summary.used) / double(std::max<std::size_t>(1, last.summary.samples));
  result.changed_fraction = double(last.summary.excluded) / double(std::max<std::size_t>(1, last.summary.samples));
  for (const auto& f : result.fine) result.fine_iterations += f.iterations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reportProgress(options_.progress, "change-robust alignment", 1.0);
  return result;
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
    << 100.0 * fraction_used << "% of the samples, " << rounds << " rounds, " << seconds << " s";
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
    << "  time                     " << seconds << " s\n";
  if (coarse.voxel > 0.0) s << coarse.FullReport();
  for (std::size_t i = 0; i < fine.size(); ++i) s << "round " << i << ": " << fine[i].BriefReport() << "\n";
  return s.str();
}

}  // namespace volchange::registration
