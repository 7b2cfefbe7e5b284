#include <volchange/registration/robust_point_to_plane_icp.h>

#include "clouds/local_planes.h"
#include <volchange/common/parallel_for.h>
#include "clouds/point_search.h"
#include "clouds/voxel_sampling.h"

#include <volchange/common/error.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace volchange::registration {

namespace {
constexpr std::size_t kMinPlanes = 50;
constexpr double kTukeyC = 4.685;  // 95 % efficiency under Gaussian noise
constexpr double kHuberK = 1.345;  // likewise
constexpr double kMadToSigma = 1.4826;
/// The constraint check measures on planes this many reference voxels wide. The scatter of fitted
/// normals about a flat surface gives it a spurious hold on sliding that grows with noise / patch size
/// squared; at four voxels a plane's tilt noise is ~16 times smaller, so a flat site scores orders of
/// magnitude under the threshold while walls and roofs, larger than a patch, keep their hold.
constexpr double kConstraintVoxels = 4.0;
/// Neighbours per wide plane: smooth normals for the constraint check, whatever the fit's own planes use.
constexpr int kConstraintNeighbours = 12;
/// Summary::agreement counts residuals under this many reference voxels (Tukey-weighted): several
/// noise levels, far under the shift between look-alike structures.
constexpr double kAgreementVoxels = 1.0;
/// Cells of the clustered covariance (clusteredCovariance): as wide as the constraint check's planes,
/// about twice a reference plane's own neighbourhood, so that residuals sharing a plane share a cell.
constexpr double kClusterVoxels = 4.0;
}  // namespace

namespace {
/// Planes through a cloud's voxel centroids: what the other date's samples are measured against.
struct PlaneSet {
  double voxel = 0.0;
  std::vector<Eigen::Vector3f> anchors;  // voxel centroids: what the nearest-neighbour search runs on
  std::vector<Eigen::Vector3d> centres;  // plane through each anchor's neighbourhood: point ...
  std::vector<Eigen::Vector3d> normals;  // ... and normal
  std::vector<std::uint8_t> planar;      // smooth enough to measure against
  std::vector<float> offset_variance;    // the plane's uncertainty at its centre (LocalPlane::offsetVariance) ...
  std::vector<Eigen::Matrix3f> tilt;     // ... and how it grows away from it
  std::unique_ptr<detail::PointSearch> search;

  /// The plane's own variance along its normal at \p q (LocalPlane::offsetVariance).
  double variance(int j, const Eigen::Vector3d& q) const {
    const Eigen::Vector3d d = q - centres[j];
    return offset_variance[j] + d.dot(tilt[j].cast<double>() * d);
  }
};

/// Planes through each voxel centroid's \p smallest to \p largest nearest centroids: grown one centroid
/// at a time, closest first, while the next one lies on the plane so far, within \p stop_sigmas of the
/// cloud's plane noise (the median residual of the smallest planes, most of which lie inside a face)
/// and the plane's own uncertainty there: a plane stops where the next centroid would carry it over an
/// edge onto another face. \p smallest equal to \p largest: a fixed count.
PlaneSet fitPlaneSet(const std::vector<Eigen::Vector3f>& points, double voxel, int smallest, int largest,
                     double stop_sigmas, double max_variation, int threads) {
  PlaneSet set;
  set.voxel = voxel;
  set.anchors = detail::voxelCentroids(points, voxel);
  set.search = std::make_unique<detail::PointSearch>(set.anchors);
  const std::size_t n = set.anchors.size();
  set.centres.resize(n);
  set.normals.resize(n);
  set.planar.assign(n, 0);
  set.offset_variance.assign(n, 0.0f);
  set.tilt.assign(n, Eigen::Matrix3f::Zero());
  smallest = std::min(smallest, largest);
  // The cloud's plane noise (m^2): the median residual variance (lambda_min / (n - 3), unbiased on a
  // true plane) of the smallest planes; never under (a thousandth of a voxel)^2, for noise-free data.
  double noise = HUGE_VAL;
  if (smallest < largest && n > 0) {
    std::vector<double> v(n, HUGE_VAL);
    parallelForEach(n, 512, threads, [&](std::size_t i) {
      std::vector<int> idx;
      std::vector<float> sq;
      set.search->nearestK(set.anchors[i], smallest, idx, sq);
      const detail::LocalPlane plane = detail::fitPlane(set.anchors, idx);
      if (plane.valid && plane.count > 3.0) v[i] = plane.misfit * plane.count / (plane.count - 3.0);
    });
    std::nth_element(v.begin(), v.begin() + n / 2, v.end());
    if (std::isfinite(v[n / 2])) noise = std::max(v[n / 2], 1e-6 * voxel * voxel);
  }
  parallelForEach(n, 512, threads, [&](std::size_t i) {
    std::vector<int> idx;
    std::vector<float> sq;
    set.search->nearestK(set.anchors[i], largest, idx, sq);
    const std::vector<int> all = idx;
    if (std::isfinite(noise)) idx.resize(std::min<std::size_t>(idx.size(), std::size_t(smallest)));
    detail::LocalPlane plane = detail::fitPlane(set.anchors, idx);
    while (idx.size() < all.size() && plane.valid) {
      const Eigen::Vector3d q = set.anchors[all[idx.size()]].cast<double>();
      const double d = plane.normal.dot(q - plane.centroid);
      if (d * d > stop_sigmas * stop_sigmas * (noise + plane.offsetVariance(q))) break;
      idx.push_back(all[idx.size()]);
      plane = detail::fitPlane(set.anchors, idx);
    }
    set.centres[i] = plane.valid ? plane.centroid : set.anchors[i].cast<double>();
    set.normals[i] = plane.normal;
    set.planar[i] = plane.valid && plane.variation <= max_variation;
    set.offset_variance[i] = float(plane.offsetVariance(plane.centroid));
    set.tilt[i] = plane.tilt.cast<float>();
  });
  return set;
}

/// Raw points, one per voxel, about \p count of them: real samples keep the data's own noise.
/// \p spacing: the points' median spacing (detail::medianSpacing; a kd-tree over all of them, so measured
/// once per cloud by the caller).
std::vector<Eigen::Vector3d> samplesOf(const std::vector<Eigen::Vector3f>& points, double spacing, std::size_t count) {
  const double voxel = detail::voxelForCount(points, count, std::max(spacing, 1e-4));
  std::vector<Eigen::Vector3d> samples;
  for (std::size_t i : detail::voxelRepresentatives(points, voxel)) samples.push_back(points[i].cast<double>());
  return samples;
}

/// The reference voxel: two spacings or more, so that each centroid averages a few samples and the
/// planes are less noisy than the points measured against them.
double planeVoxel(const std::vector<Eigen::Vector3f>& points, double spacing, std::size_t count) {
  return detail::voxelForCount(points, count, std::max(2.0 * spacing, 1e-4));
}
/// The fit's covariance by the cluster-robust (sandwich) estimate H^-1 B H^-1: H the weighted normal
/// matrix of every used residual, B the sum over cells of \p cell metres of each cell's score (weight x
/// residual x Jacobian, summed over its samples) squared. Residuals in one cell share the planes they
/// are measured against, and a misfit spans a surface; counted per sample as independent (sigma^2 H^-1)
/// they made the prediction 2-9 times too small on the generated repetitive sites. (roll, pitch, yaw)
/// in radians, (x, y, z) in m, about \p centre.
Eigen::Matrix<double, 6, 6> clusteredCovariance(const std::vector<Eigen::Vector3d>& at, const std::vector<Eigen::Vector3d>& normal,
                                                const std::vector<double>& residual, const std::vector<double>& weight,
                                                const Eigen::Vector3d& centre, double cell) {
  Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
  std::unordered_map<std::uint64_t, Eigen::Matrix<double, 6, 1>> score;
  auto key = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = ((p - centre) / cell).array().floor();
    return (std::uint64_t(std::int64_t(q.x()) & 0x1FFFFF) << 42) | (std::uint64_t(std::int64_t(q.y()) & 0x1FFFFF) << 21) |
           std::uint64_t(std::int64_t(q.z()) & 0x1FFFFF);
  };
  for (std::size_t i = 0; i < at.size(); ++i) {
    if (weight[i] <= 0.0) continue;
    Eigen::Matrix<double, 6, 1> j;
    j << (at[i] - centre).cross(normal[i]), normal[i];
    h += weight[i] * j * j.transpose();
    auto [it, fresh] = score.try_emplace(key(at[i]), Eigen::Matrix<double, 6, 1>::Zero());
    it->second += weight[i] * residual[i] * j;
  }
  Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Zero();
  for (const auto& [k, g] : score) b += g * g.transpose();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(h);
  if (ldlt.info() != Eigen::Success) return Eigen::Matrix<double, 6, 6>::Identity() * 1e30;
  const Eigen::Matrix<double, 6, 6> hi = ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  return hi * b * hi;
}
}  // namespace

struct RobustPointToPlaneIcp::Reference {
  PlaneSet planes;
  std::vector<Eigen::Vector3d> samples;  // measured against the target's planes in a symmetric fit
  // The same surfaces at kConstraintVoxels: what the constraint check measures on.
  std::vector<Eigen::Vector3f> wide_anchors;
  std::vector<Eigen::Vector3f> wide_normals;
  std::vector<double> wide_planar;
  std::unique_ptr<detail::PointSearch> wide_search;
};

struct RobustPointToPlaneIcp::Target {
  std::vector<Eigen::Vector3d> samples;  // measured against the reference's planes
  PlaneSet planes;                       // what the reference's samples are measured against
};

RobustPointToPlaneIcp::RobustPointToPlaneIcp() = default;
RobustPointToPlaneIcp::~RobustPointToPlaneIcp() = default;

bool RobustPointToPlaneIcp::Options::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (reference_points < kMinPlanes) return fail("reference_points must be at least " + std::to_string(kMinPlanes));
  if (target_points < kMinPlanes) return fail("target_points must be at least " + std::to_string(kMinPlanes));
  if (plane_neighbours < 3) return fail("plane_neighbours must be at least 3");
  if (min_plane_neighbours < 3 || min_plane_neighbours > plane_neighbours)
    return fail("min_plane_neighbours must be in [3, plane_neighbours]");
  if (!(plane_stop_sigmas > 0.0)) return fail("plane_stop_sigmas must be positive");
  if (plane_candidates < 1) return fail("plane_candidates must be at least 1");
  if (!(min_normal_agreement >= 0.0 && min_normal_agreement <= 1.0)) return fail("min_normal_agreement must be in [0, 1]");
  if (!(max_surface_variation > 0.0 && max_surface_variation <= 1.0 / 3.0))
    return fail("max_surface_variation must be in (0, 1/3]");
  if (!(initial_max_distance >= 0.0)) return fail("initial_max_distance must be >= 0");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (!(tolerance > 0.0)) return fail("tolerance must be positive");
  if (!(min_sigma > 0.0)) return fail("min_sigma must be positive");
  if (!(agreement_scale >= 0.0)) return fail("agreement_scale must be >= 0 (0: one reference voxel)");
  if (!(min_constraint_ratio >= 0.0 && min_constraint_ratio < 1.0)) return fail("min_constraint_ratio must be in [0, 1)");
  if (threads < 0) return fail("threads must be >= 0 (0: all cores)");
  return true;
}

void RobustPointToPlaneIcp::setReference(const std::vector<Eigen::Vector3f>& reference) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("fine alignment: " + why);
  if (reference.size() < kMinPlanes)
    throw Error("fine alignment: the reference has fewer than " + std::to_string(kMinPlanes) + " points");
  auto ref = std::make_unique<Reference>();
  const double spacing = detail::medianSpacing(reference, options_.threads);
  ref->planes = fitPlaneSet(reference, planeVoxel(reference, spacing, options_.reference_points),
                            options_.min_plane_neighbours, options_.plane_neighbours, options_.plane_stop_sigmas,
                            options_.max_surface_variation, options_.threads);
  if (std::count(ref->planes.planar.begin(), ref->planes.planar.end(), 1) < std::ptrdiff_t(kMinPlanes))
    throw Error("fine alignment: the reference has almost no smooth surface to measure against");
  if (options_.symmetric) ref->samples = samplesOf(reference, spacing, options_.target_points);
  ref->wide_anchors = detail::voxelCentroids(ref->planes.anchors, kConstraintVoxels * ref->planes.voxel);
  ref->wide_search = std::make_unique<detail::PointSearch>(ref->wide_anchors);
  ref->wide_normals.assign(ref->wide_anchors.size(), Eigen::Vector3f::UnitZ());
  ref->wide_planar.assign(ref->wide_anchors.size(), 0.0);
  parallelForEach(ref->wide_anchors.size(), 512, options_.threads, [&](std::size_t i) {
    std::vector<int> idx;
    std::vector<float> sq;
    ref->wide_search->nearestK(ref->wide_anchors[i], kConstraintNeighbours, idx, sq);
    const detail::LocalPlane plane = detail::fitPlane(ref->wide_anchors, idx);
    ref->wide_normals[i] = plane.normal.cast<float>();
    ref->wide_planar[i] = plane.valid && plane.variation <= options_.max_surface_variation;
  });
  reference_ = std::move(ref);
}

double RobustPointToPlaneIcp::referenceConstraintRatio(std::string* weakest_direction) const {
  if (!reference_) throw Error("fine alignment: setReference() was not called");
  const auto s = detail::constraintStrength(reference_->wide_anchors, reference_->wide_normals, reference_->wide_planar);
  if (weakest_direction) *weakest_direction = s.describe();
  return s.ratio;
}

void RobustPointToPlaneIcp::setTarget(const std::vector<Eigen::Vector3f>& target) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("fine alignment: " + why);
  target_ = prepareTarget(target);
}

void RobustPointToPlaneIcp::resample(const std::vector<Eigen::Vector3f>& reference,
                                     const std::vector<Eigen::Vector3f>& target) {
  if (!reference_ || !target_) throw Error("fine alignment: setReference() and setTarget() must be called first");
  std::string why;
  if (!options_.IsValid(&why)) throw Error("fine alignment: " + why);
  if (options_.symmetric)
    reference_->samples = samplesOf(reference, detail::medianSpacing(reference, options_.threads), options_.target_points);
  target_->samples = samplesOf(target, detail::medianSpacing(target, options_.threads), options_.target_points);
}

std::unique_ptr<RobustPointToPlaneIcp::Target> RobustPointToPlaneIcp::prepareTarget(
    const std::vector<Eigen::Vector3f>& target) const {
  if (target.size() < kMinPlanes)
    throw Error("fine alignment: the target has fewer than " + std::to_string(kMinPlanes) + " points");
  auto out = std::make_unique<Target>();
  const double spacing = detail::medianSpacing(target, options_.threads);
  out->samples = samplesOf(target, spacing, options_.target_points);
  if (options_.symmetric || options_.plane_candidates > 1)
    out->planes = fitPlaneSet(target, planeVoxel(target, spacing, options_.reference_points),
                              options_.min_plane_neighbours, options_.plane_neighbours, options_.plane_stop_sigmas,
                              options_.max_surface_variation, options_.threads);
  return out;
}

RobustPointToPlaneIcp::Result RobustPointToPlaneIcp::align(const std::vector<Eigen::Vector3f>& target,
                                                           const SimilarityTransform& initial,
                                                           const Exclusion& exclude) const {
  if (!reference_) throw Error("fine alignment: setReference() was not called");
  return align(*prepareTarget(target), initial, exclude, options_.max_iterations);
}

RobustPointToPlaneIcp::Result RobustPointToPlaneIcp::align(const SimilarityTransform& initial,
                                                           const Exclusion& exclude) const {
  if (!target_) throw Error("fine alignment: setTarget() was not called");
  return align(*target_, initial, exclude, options_.max_iterations);
}

RobustPointToPlaneIcp::Result RobustPointToPlaneIcp::evaluate(const SimilarityTransform& transform,
                                                              const Exclusion& exclude) const {
  if (!target_) throw Error("fine alignment: setTarget() was not called");
  return align(*target_, transform, exclude, 0);
}

RobustPointToPlaneIcp::Result RobustPointToPlaneIcp::align(const Target& prepared, const SimilarityTransform& initial,
                                                           const Exclusion& exclude, int max_iterations) const {
  const auto start = std::chrono::steady_clock::now();
  if (!reference_) throw Error("fine alignment: setReference() was not called");
  const Reference& ref = *reference_;
  Result result;
  Summary& s = result.summary;
  s.reference_voxel = ref.planes.voxel;

  std::vector<std::uint8_t> usable = ref.planes.planar;
  if (exclude)
    parallelForEach(usable.size(), 512, options_.threads, [&](std::size_t i) {
      if (usable[i] && exclude(ref.planes.centres[i])) usable[i] = 0;
    });
  // Target samples [0, forward) against the reference's planes; in a symmetric fit the reference's
  // samples after them, against the target's planes carried by the transform.
  std::vector<Eigen::Vector3d> samples = prepared.samples;
  const std::size_t forward = samples.size();
  const PlaneSet& target_planes = prepared.planes;
  if (options_.symmetric) samples.insert(samples.end(), ref.samples.begin(), ref.samples.end());
  s.samples = samples.size();

  const bool with_scale = options_.model == TransformModel::Similarity;
  const int dof = with_scale ? 7 : 6;
  SimilarityTransform t = initial;
  double max_distance = options_.initial_max_distance > 0.0 ? options_.initial_max_distance : 3.0 * ref.planes.voxel;
  std::vector<double> residual(samples.size()), weight(samples.size()), plane_variance(samples.size(), 0.0);
  // moved: where the sample's residual is taken, in the reference frame (a reference sample stays put).
  std::vector<Eigen::Vector3d> moved(samples.size()), normal(samples.size());
  std::vector<std::uint8_t> state(samples.size());  // 0 no plane, 1 matched, 2 excluded

  // Each sample's own surface orientation (in its own frame), from its own date's planes.
  const bool by_orientation = options_.plane_candidates > 1;
  std::vector<Eigen::Vector3d> own_normal(samples.size(), Eigen::Vector3d::UnitZ());
  std::vector<std::uint8_t> own_valid(samples.size(), 0);
  if (by_orientation)
    parallelForEach(samples.size(), 512, options_.threads, [&](std::size_t i) {
      const PlaneSet& own = i < forward ? target_planes : ref.planes;
      const int j = own.search->nearest(samples[i].cast<float>(), nullptr);
      if (j < 0 || !own.planar[j]) return;
      own_normal[i] = own.normals[j];
      own_valid[i] = 1;
    });
  auto match = [&](const SimilarityTransform& tr) {
    const SimilarityTransform back = tr.inverse();
    parallelForEach(samples.size(), 512, options_.threads, [&](std::size_t i) {
      const bool is_target = i < forward;
      moved[i] = is_target ? tr(samples[i]) : samples[i];
      state[i] = 0;
      if (exclude && exclude(moved[i])) {
        state[i] = 2;
        return;
      }
      const PlaneSet& planes = is_target ? ref.planes : target_planes;
      // Searched in the planes' own frame; the gate compares distances in the reference frame.
      const Eigen::Vector3d q = is_target ? moved[i] : back(samples[i]);
      const double scale = is_target ? 1.0 : tr.scale;
      float sq = 0.0f;
      const int j = planes.search->nearest(q.cast<float>(), &sq);
      if (j < 0 || scale * scale * double(sq) > max_distance * max_distance) return;
      auto allowed = [&](int k) {
        return planes.planar[k] && (is_target ? usable[k] != 0 : !(exclude && exclude(tr(planes.centres[k]))));
      };
      int chosen = -1;
      if (by_orientation && own_valid[i]) {
        // The nearest plane of the sample's own face: near an edge or a low step the nearest plane is
        // often the other face's, along which the sample would slide.
        const Eigen::Vector3d own = (is_target ? tr.rotation : back.rotation) * own_normal[i];
        thread_local std::vector<int> near;
        thread_local std::vector<float> near_sq;
        planes.search->nearestK(q.cast<float>(), options_.plane_candidates, near, near_sq);
        for (std::size_t m = 0; m < near.size() && chosen < 0; ++m)
          if (scale * scale * double(near_sq[m]) <= max_distance * max_distance && allowed(near[m]) &&
              std::abs(planes.normals[near[m]].dot(own)) >= options_.min_normal_agreement)
            chosen = near[m];
      } else if (!by_orientation && allowed(j)) {
        chosen = j;
      }
      // A sample without a smooth surface of its own (a swaying crown, rubble, a corner) stays unmatched:
      // the plane nearest to it is not its surface. Such points are much of what the change detector
      // passes as stable within a few noise levels of the other date (crowns are clutter to it); on the
      // 40%-changed crop, fitted from the truth, those misses alone turn 0.002 deg of yaw error into 0.024.
      if (chosen < 0) return;
      // A reference point against a moved target plane is, to first order, the plane's centre moving
      // against a fixed plane through the point: the same Jacobian on (moved[i], normal[i]), the
      // residual's sign turned.
      normal[i] = is_target ? planes.normals[chosen] : Eigen::Vector3d(tr.rotation * planes.normals[chosen]);
      residual[i] = (is_target ? 1.0 : -1.0) * planes.normals[chosen].dot(q - planes.centres[chosen]) * scale;
      if (options_.plane_uncertainty_weights) plane_variance[i] = scale * scale * planes.variance(chosen, q);
      state[i] = 1;
    });
  };
  auto robustScale = [&] {
    std::vector<double> a;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (state[i] == 1) a.push_back(std::abs(residual[i]));
    if (a.size() < kMinPlanes) return -1.0;
    std::nth_element(a.begin(), a.begin() + a.size() / 2, a.end());
    return std::max(options_.min_sigma, kMadToSigma * a[a.size() / 2]);
  };
  auto weigh = [&](double sigma) {
    std::size_t used = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      weight[i] = 0.0;
      if (state[i] != 1) continue;
      // The residual's variance is the sample's noise plus the plane's own uncertainty there: a plane
      // that straddles an edge or a step, or a point far out on a plane's tilt, weighs less (as in GICP).
      const double scale2 = sigma * sigma + plane_variance[i];
      const double scale = std::sqrt(scale2);
      const double r = std::abs(residual[i]);
      if (options_.loss == RobustLoss::Tukey) {
        const double c = kTukeyC * scale;
        if (r < c) weight[i] = std::pow(1.0 - (r / c) * (r / c), 2);
      } else {
        const double k = kHuberK * scale;
        weight[i] = r <= k ? 1.0 : k / r;
      }
      weight[i] *= sigma * sigma / scale2;
      used += weight[i] > 0.0;
    }
    return used;
  };
  auto fail_few = [&] {
    std::ostringstream m;
    m << "fine alignment: fewer than " << kMinPlanes << " target samples lie near a stable reference surface "
      << "(within " << max_distance << " m): the start is too far off or the clouds do not overlap";
    return Error(m.str());
  };

  for (s.iterations = 0; s.iterations < max_iterations;) {
    reportProgress(options_.progress, "fine alignment", double(s.iterations) / max_iterations);
    match(t);
    const double sigma = robustScale();
    if (sigma < 0.0) throw fail_few();
    if (weigh(sigma) < kMinPlanes) throw fail_few();
    // Normal equations about the weighted centroid, where rotation, scale and translation decouple best.
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    double wsum = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i) g += weight[i] * moved[i], wsum += weight[i];
    g /= wsum;
    Eigen::Matrix<double, 7, 7> h = Eigen::Matrix<double, 7, 7>::Zero();
    Eigen::Matrix<double, 7, 1> b = Eigen::Matrix<double, 7, 1>::Zero();
    double radius2 = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (weight[i] <= 0.0) continue;
      const Eigen::Vector3d d = moved[i] - g;
      Eigen::Matrix<double, 7, 1> j;
      j << d.cross(normal[i]), normal[i], normal[i].dot(d);
      h += weight[i] * j * j.transpose();
      b += weight[i] * residual[i] * j;
      radius2 = std::max(radius2, d.squaredNorm());
    }
    const Eigen::VectorXd delta = -h.topLeftCorner(dof, dof).ldlt().solve(b.head(dof));
    if (!delta.allFinite()) break;  // singular: the constraint check below names the cause
    SimilarityTransform step;
    const Eigen::Vector3d omega = delta.head<3>();
    if (omega.norm() > 0.0) step.rotation = Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
    step.scale = with_scale ? 1.0 + delta(6) : 1.0;
    step.translation = g + delta.segment<3>(3) - step.scale * (step.rotation * g);
    t = step * t;
    ++s.iterations;
    max_distance = std::min(max_distance, 2.0 * ref.planes.voxel + kTukeyC * sigma);
    const double motion = delta.segment<3>(3).norm() +
                          (omega.norm() + (with_scale ? std::abs(delta(6)) : 0.0)) * std::sqrt(radius2);
    if (motion < options_.tolerance) {
      s.converged = true;
      break;
    }
  }

  // Report on the final transform, with the weights the final residuals give.
  match(t);
  s.sigma = robustScale();
  if (s.sigma < 0.0 || weigh(s.sigma) < kMinPlanes) throw fail_few();
  double ss = 0.0;
  std::vector<Eigen::Vector3f> used_points, used_normals;
  std::vector<double> used_weights;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    s.excluded += state[i] == 2;
    if (weight[i] <= 0.0) continue;
    ++s.used;
    ss += residual[i] * residual[i];
    // Measured on the wide plane under the sample, for the reason given at kConstraintVoxels.
    const int w = ref.wide_search->nearest(moved[i].cast<float>(), nullptr);
    if (w < 0 || ref.wide_planar[w] == 0.0) continue;
    used_points.push_back(moved[i].cast<float>());
    used_normals.push_back(ref.wide_normals[w]);
    used_weights.push_back(weight[i]);
  }
  s.rms = std::sqrt(ss / double(s.used));
  // How much of both dates this motion explains, at one scale whatever the fit's own sigma, so that the
  // figures of different hypotheses compare: residuals well beyond the noise count nothing.
  const double c = options_.agreement_scale > 0.0 ? options_.agreement_scale : kAgreementVoxels * ref.planes.voxel;
  double agreeing = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (state[i] == 1 && std::abs(residual[i]) < c) agreeing += std::pow(1.0 - std::pow(residual[i] / c, 2), 2);
  s.agreement = agreeing / double(std::max<std::size_t>(1, samples.size()));

  const detail::ConstraintStrength strength = detail::constraintStrength(used_points, used_normals, used_weights);
  s.constraint_ratio = strength.ratio;
  s.predicted_deviation = strength.predictedDeviation(s.sigma);
  s.predicted_deviation.head<3>() *= 180.0 / M_PI;
  s.covariance_centre = strength.centre;
  s.covariance = clusteredCovariance(moved, normal, residual, weight, strength.centre, kClusterVoxels * ref.planes.voxel);
  // Never under what the noise alone leaves (a cell structure that happens to cancel).
  const Eigen::Matrix<double, 6, 6> noise_only = strength.covariance(s.sigma);
  for (int k = 0; k < 6; ++k) s.covariance(k, k) = std::max(s.covariance(k, k), noise_only(k, k));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (strength.ratio < options_.min_constraint_ratio)
    throw Error("fine alignment: degenerate geometry: the stable surfaces do not constrain the " +
                strength.describe() + " (constraint ratio " + std::to_string(strength.ratio) + ", at least " +
                std::to_string(options_.min_constraint_ratio) + " needed; at the residuals' scale the stable "
                "surfaces would leave standard deviations of " + strength.describePredictedDeviation(s.sigma) +
                "); a planar or single-surface scene cannot be aligned");
  result.transform = t;
  reportProgress(options_.progress, "fine alignment", 1.0);
  return result;
}

std::string RobustPointToPlaneIcp::Summary::BriefReport() const {
  std::ostringstream s;
  s << "fine: " << iterations << " iterations" << (converged ? "" : " (not converged)") << ", " << used << "/"
    << samples << " samples used, rms " << rms << " m, sigma " << sigma << " m, " << seconds << " s";
  return s.str();
}

std::string RobustPointToPlaneIcp::Summary::FullReport() const {
  std::ostringstream s;
  s << "Fine alignment (robust point-to-plane ICP)\n"
    << "  iterations          " << iterations << (converged ? " (converged)" : " (iteration limit)") << "\n"
    << "  target samples      " << samples << ", used " << used << ", in changed space " << excluded << "\n"
    << "  reference voxel     " << reference_voxel << " m\n"
    << "  robust sigma        " << sigma << " m\n"
    << "  rms (used samples)  " << rms << " m\n"
    << "  constraint ratio    " << constraint_ratio << "\n"
    << "  predicted sd        x " << 1e3 * predicted_deviation(3) << ", y " << 1e3 * predicted_deviation(4) << ", z "
    << 1e3 * predicted_deviation(5) << " mm; roll " << predicted_deviation(0) << ", pitch " << predicted_deviation(1)
    << ", yaw " << predicted_deviation(2) << " deg\n"
    << "  time                " << seconds << " s\n";
  return s.str();
}

}  // namespace volchange::registration
