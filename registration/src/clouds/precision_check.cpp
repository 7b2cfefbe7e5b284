#include "clouds/precision_check.h"

#include <volchange/common/error.h>

#include <Eigen/Geometry>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace volchange::registration::detail {

namespace {

constexpr int kPartIterations = 20;
/// Sectors about the centre for the delete-a-sector jackknife: each left out in turn. More give the
/// variance more degrees of freedom, at one short fit each; each must stay wide enough that what biases
/// one (an edge's planes, a misfit along a wall) is its own, not its neighbour's.
constexpr int kSectors = 8;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// (rotation vector, translation of the point the whole maps to \p centre) of \p part relative to \p whole.
Eigen::Matrix<double, 6, 1> departure(const SimilarityTransform& part, const SimilarityTransform& whole,
                                      const Eigen::Vector3d& centre) {
  Eigen::Matrix<double, 6, 1> d;
  const Eigen::AngleAxisd r(part.rotation * whole.rotation.transpose());
  d.head<3>() = r.angle() * r.axis();
  const Eigen::Vector3d x = whole.inverse()(centre);
  d.tail<3>() = part(x) - whole(x);
  return d;
}

}  // namespace

Eigen::Matrix<double, 6, 6> covarianceAbout(const Eigen::Matrix<double, 6, 6>& covariance, const Eigen::Vector3d& from,
                                            const Eigen::Vector3d& to) {
  // A small motion (w, v) about `from` is (w, v + w x (to - from)) about `to`.
  Eigen::Matrix<double, 6, 6> j = Eigen::Matrix<double, 6, 6>::Identity();
  j.bottomLeftCorner<3, 3>() = -skew(to - from);
  return j * covariance * j.transpose();
}

PrecisionCheck checkPrecision(RobustPointToPlaneIcp& fine, const RobustPointToPlaneIcp::Result& whole,
                              const RobustPointToPlaneIcp::Exclusion& stable_exclusion,
                              const RobustPointToPlaneIcp::Exclusion& grown_exclusion) {
  const Eigen::Vector3d c = whole.summary.covariance_centre;
  const Eigen::Matrix<double, 6, 6>& whole_cov = whole.summary.covariance;
  // Cut through the stable samples' centroid along the reference frame's x and y: halves, then quadrants.
  std::vector<std::function<bool(const Eigen::Vector3d&)>> parts;
  for (int axis = 0; axis < 2; ++axis)
    for (int side = 0; side < 2; ++side)
      parts.push_back([=](const Eigen::Vector3d& p) { return (p(axis) < c(axis)) == (side == 0); });
  for (int q = 0; q < 4; ++q)
    parts.push_back([=](const Eigen::Vector3d& p) { return (p.x() < c.x()) == (q & 1) && (p.y() < c.y()) == (q >> 1); });

  // A part starts at the whole's answer, within its noise of its own: one that still moves after this
  // many iterations slides along what its own surfaces leave free, and says nothing of the whole's.
  const RobustPointToPlaneIcp::Options saved = fine.options();
  RobustPointToPlaneIcp::Options o = saved;
  o.max_iterations = std::min(o.max_iterations, kPartIterations);
  o.initial_max_distance = 2.0 * whole.summary.reference_voxel + 6.0 * whole.summary.sigma;
  fine.setOptions(o);
  PrecisionCheck check;
  std::vector<Eigen::Matrix<double, 6, 1>> z2;
  for (const auto& inside : parts) {
    RobustPointToPlaneIcp::Result r;
    try {
      r = fine.align(whole.transform, [&](const Eigen::Vector3d& p) { return !inside(p) || stable_exclusion(p); });
    } catch (const Error&) {
      continue;  // too little stable surface in this part, or none that fixes every motion
    }
    if (!r.summary.converged) continue;
    const Eigen::Matrix<double, 6, 1> d = departure(r.transform, whole.transform, c);
    const Eigen::Matrix<double, 6, 6> cov = covarianceAbout(r.summary.covariance, r.summary.covariance_centre, c);
    // A part's fit shares its data with the whole's: the departure's variance is the difference of the
    // two (a half: about the whole's own), never taken under half the whole's.
    const Eigen::Matrix<double, 6, 1> var = (cov.diagonal() - whole_cov.diagonal()).cwiseMax(0.5 * whole_cov.diagonal());
    z2.push_back(d.cwiseAbs2().cwiseQuotient(var.cwiseMax(1e-30)));
  }
  // The delete-a-sector jackknife: the whole refitted with each of kSectors disjoint sectors about the
  // centre left out. Its variance, (G - 1) / G times the sum of the squared departures, counts whatever
  // the sectors do not share (the planes of an edge, a misfit along a wall, a change the mask left),
  // however it is correlated inside a sector; the clustered covariance counts only what correlates
  // within a cell. From the truth, on the true change mask, the fine fit's yaw and x/y errors reached 4-7
  // times the clustered prediction on the generated repetitive sites, with cells of 4 or 16 voxels alike.
  std::vector<Eigen::Matrix<double, 6, 1>> left_out;
  for (int g = 0; g < kSectors; ++g) {
    auto in_sector = [=](const Eigen::Vector3d& p) {
      const double a = std::atan2(p.y() - c.y(), p.x() - c.x()) + M_PI;
      return std::min(kSectors - 1, int(a / (2.0 * M_PI) * kSectors)) == g;
    };
    RobustPointToPlaneIcp::Result r;
    try {
      r = fine.align(whole.transform, [&](const Eigen::Vector3d& p) { return in_sector(p) || stable_exclusion(p); });
    } catch (const Error&) {
      continue;
    }
    if (r.summary.converged) left_out.push_back(departure(r.transform, whole.transform, c));
  }
  // The mask's own uncertainty: the whole refitted with the changed space grown. Its departure is the
  // samples it leaves out (their share of the noise: the variance difference, a nested subset) plus what
  // the mask's edge biases; only the excess counts.
  if (grown_exclusion) {
    try {
      // Unsettled after the short fit, its departure so far still bounds how far the mask moves it.
      const RobustPointToPlaneIcp::Result r = fine.align(whole.transform, grown_exclusion);
      const Eigen::Matrix<double, 6, 1> d = departure(r.transform, whole.transform, c);
      const Eigen::Matrix<double, 6, 6> cov = covarianceAbout(r.summary.covariance, r.summary.covariance_centre, c);
      const Eigen::Matrix<double, 6, 1> noise = (cov.diagonal() - whole_cov.diagonal()).cwiseMax(0.0);
      check.mask = (d.cwiseAbs2() - noise).cwiseMax(0.0).cwiseQuotient(whole_cov.diagonal().cwiseMax(1e-30)).cwiseSqrt();
    } catch (const Error&) {
      // too little stable surface left once the mask is grown: the term is not measured
    }
  }
  fine.setOptions(saved);
  check.sectors = int(left_out.size());
  if (check.sectors >= PrecisionCheck::kMinSettled) {
    Eigen::Matrix<double, 6, 1> var = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& d : left_out) var += d.cwiseAbs2();
    var *= double(check.sectors - 1) / double(check.sectors);
    // A variance from G - 1 degrees of freedom: 3 of its standard deviations cover what 3 true ones
    // would (99.73 %) only at Student's t quantile, 1.5 times wider at 7 (Debian's Boost.Math).
    const boost::math::students_t t(check.sectors - 1);
    const double widen = boost::math::quantile(t, 0.99865) / 3.0;
    check.jackknife = widen * var.cwiseQuotient(whole_cov.diagonal().cwiseMax(1e-30)).cwiseSqrt();
  }
  check.parts = int(z2.size());
  auto withMask = [&](const Eigen::Matrix<double, 6, 1>& k) {
    return (k.cwiseAbs2() + check.mask.cwiseAbs2()).cwiseSqrt();
  };
  if (check.parts < PrecisionCheck::kMinSettled) {
    check.inflation = withMask(check.jackknife.cwiseMax(1.0));
    return check;
  }
  // The mean over the parts that settled: a part that still slides was skipped above, every other
  // disagreement counts (the median, tried first, left the error over 3 standard deviations on a third
  // of the generated repetitive sites).
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero();
  for (const auto& z : z2) mean += z;
  check.inflation = withMask((mean / double(z2.size())).cwiseSqrt().cwiseMax(check.jackknife).cwiseMax(1.0));
  return check;
}

}  // namespace volchange::registration::detail
