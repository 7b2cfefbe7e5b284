#include "repetitive_sites.h"

#include "repetitive_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/robust_point_to_plane_icp.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

namespace volchange::bench {

namespace reg = volchange::registration;

namespace {

/// Each motion's error (roll, pitch, yaw in degrees; x, y, z in m at \p centre) of \p got against \p truth.
Eigen::Matrix<double, 6, 1> motionErrors(const reg::SimilarityTransform& got, const reg::SimilarityTransform& truth,
                                         const Eigen::Vector3d& centre) {
  const Eigen::AngleAxisd d(Eigen::Quaterniond(got.rotation * truth.rotation.transpose()));
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = d.angle() * d.axis() * 180.0 / M_PI;
  e.tail<3>() = got(centre) - truth(centre);
  return e;
}

/// --detail: the fine fit started from the truth on the truly stable space (within two spacings of no
/// truly changed point): what is left is the formulation's and the surfaces' own error, no mask's.
/// \p planes: their largest and smallest count and where they stop (RobustPointToPlaneIcp::Options::
/// plane_neighbours, min_plane_neighbours, plane_stop_sigmas; 0: the default), for the ablation.
struct PlaneSupport {
  int largest = 0, smallest = 0;
  double stop_sigmas = 0.0;
  std::size_t samples = 0;  ///< --samples: RobustPointToPlaneIcp::Options::target_points (0: the default)
};
void fitOnTrueMask(const test::RepetitivePair& pair, const PlaneSupport& planes) {
  const Eigen::Vector3d o = pair.reference.shift;
  const reg::SimilarityTransform local = pair.truth.rebased(o, o);
  const auto near = test::trulyChangedSpace(pair);
  reg::RobustPointToPlaneIcp fine;
  if (planes.largest > 0) fine.options().plane_neighbours = planes.largest;
  if (planes.smallest > 0) fine.options().min_plane_neighbours = planes.smallest;
  if (planes.stop_sigmas > 0.0) fine.options().plane_stop_sigmas = planes.stop_sigmas;
  if (planes.samples > 0) fine.options().target_points = planes.samples;
  reg::RobustPointToPlaneIcp::Result r;
  try {
    fine.setReference(pair.reference.points);
    fine.setTarget(pair.target.points);
    r = fine.align(local, near);
  } catch (const Error& e) {
    std::printf("|  | true mask, from truth | refused: %s |\n", e.what());
    return;
  }
  const Eigen::Matrix<double, 6, 1> e = motionErrors(r.transform, local, r.summary.covariance_centre);
  Eigen::Matrix<double, 6, 1> sd = r.summary.covariance.diagonal().cwiseSqrt();
  sd.head<3>() *= 180.0 / M_PI;
  std::printf("|  | true mask, from truth | %s | err %.4f %.4f %.4f deg %.1f %.1f %.1f mm | z %.1f %.1f %.1f %.1f %.1f %.1f |\n",
              r.summary.converged ? "converged" : "not converged", e(0), e(1), e(2), 1e3 * e(3), 1e3 * e(4), 1e3 * e(5),
              e(0) / sd(0), e(1) / sd(1), e(2) / sd(2), e(3) / sd(3), e(4) / sd(4), e(5) / sd(5));
}

/// One site's alignment: accepted (with its errors) or refused.
struct Outcome {
  bool accepted = false;
  reg::AlignmentResult result;
  double translation_mm = 0.0, rotation_deg = 0.0, ratio = 0.0, cpu = 0.0;
};

/// Aligns \p pair, prints its row (\p label after the seed) and returns it. \p planes: --detail's extra rows.
Outcome alignSite(const test::RepetitivePair& pair, const reg::AlignmentOptions& options, int seed,
                  const PlaneSupport* planes, const char* label) {
  Outcome out;
  const std::clock_t cpu0 = std::clock();
  auto cpu = [&] { return double(std::clock() - cpu0) / CLOCKS_PER_SEC; };
  try {
    const reg::AlignmentResult r = reg::alignToReference(pair.reference, pair.target, options);
    out.cpu = cpu();
    out.accepted = true;
    out.result = r;
    const reg::SimilarityTransform got = r.global();
    const Eigen::Vector3d centre = r.deviation_centre + r.origin;
    const double t = (got(centre) - pair.truth(centre)).norm();
    const Eigen::AngleAxisd d(Eigen::Quaterniond(got.rotation * pair.truth.rotation.transpose()));
    const double a = d.angle() * 180.0 / M_PI;
    // Each of the six motions against its own standard deviation.
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = (d.angle() * d.axis() * 180.0 / M_PI).cwiseAbs();
    e.tail<3>() = (got(centre) - pair.truth(centre)).cwiseAbs();
    out.ratio = e.cwiseQuotient(r.standard_deviation.cwiseMax(1e-12)).maxCoeff();
    out.translation_mm = 1e3 * t, out.rotation_deg = a;
    const double runner = r.candidates.size() > 1 ? r.candidates[1].agreement / r.candidates[0].agreement : 0.0;
    std::printf("| %d%s | %.0f%% | accepted | %.1f | %.4f | %.2f | %.1f | %zu motions, runner-up %.2f, sd x %.1f mm yaw "
                "%.4f deg, widened up to %.1f, %zu samples (lever %.2f), CPU %.1f s |\n",
                seed, label, 100.0 * pair.changed_fraction, 1e3 * t, a, out.ratio, r.seconds, r.candidates.size(), runner,
                1e3 * r.standard_deviation(3), r.standard_deviation(2), r.precision_inflation.maxCoeff(), r.fine_samples,
                r.rotation_lever, out.cpu);
    if (planes) {
      const Eigen::Matrix<double, 6, 1> s = motionErrors(got, pair.truth, centre);
      std::printf("|  | align | z %.1f %.1f %.1f %.1f %.1f %.1f | sd %.4f %.4f %.4f deg %.1f %.1f %.1f mm | infl %.1f %.1f %.1f %.1f %.1f %.1f | rounds %d |\n",
                  s(0) / r.standard_deviation(0), s(1) / r.standard_deviation(1), s(2) / r.standard_deviation(2),
                  s(3) / r.standard_deviation(3), s(4) / r.standard_deviation(4), s(5) / r.standard_deviation(5),
                  r.standard_deviation(0), r.standard_deviation(1), r.standard_deviation(2), 1e3 * r.standard_deviation(3),
                  1e3 * r.standard_deviation(4), 1e3 * r.standard_deviation(5), r.precision_inflation(0),
                  r.precision_inflation(1), r.precision_inflation(2), r.precision_inflation(3), r.precision_inflation(4),
                  r.precision_inflation(5), r.rounds);
      fitOnTrueMask(pair, *planes);
    }
  } catch (const reg::AmbiguousAlignment& e) {
    out.cpu = cpu();
    // Is the truth one of the two named?
    std::string which = "truth not named";
    for (std::size_t k = 0; k < e.candidates().size(); ++k) {
      const reg::SimilarityTransform c = e.candidates()[k].global;
      if ((c(pair.centre) - pair.truth(pair.centre)).norm() < 0.05) which = "truth is candidate " + std::to_string(k + 1);
    }
    std::printf("| %d%s | %.0f%% | refused (ambiguous) | - | - | - | - | %s: %s |\n", seed, label,
                100.0 * pair.changed_fraction, which.c_str(), e.what());
  } catch (const Error& e) {
    out.cpu = cpu();
    std::printf("| %d%s | %.0f%% | refused | - | - | - | - | %s |\n", seed, label, 100.0 * pair.changed_fraction, e.what());
  }
  return out;
}

/// The issue-18 summary over the sites added, and the medians.
struct Tally {
  int accepted = 0, refused = 0, within_2cm = 0, off_5cm = 0, covered = 0, denser = 0;
  // Over the accepted sites: translation (mm) and rotation (deg) error, sd x (mm) and yaw (deg), the
  // largest error / sd; CPU seconds over every site.
  std::vector<double> errors_mm, errors_deg, sds_mm, sds_deg, ratios, cpus;
  void add(const Outcome& o, const reg::AlignmentOptions& options) {
    cpus.push_back(o.cpu);
    if (!o.accepted) {
      ++refused;
      return;
    }
    ++accepted;
    within_2cm += o.translation_mm < 20.0 && o.rotation_deg < 0.01;
    off_5cm += o.translation_mm > 50.0;
    covered += o.ratio <= 3.0;
    denser += o.result.fine_samples > options.fine_options.target_points;
    errors_mm.push_back(o.translation_mm), errors_deg.push_back(o.rotation_deg), ratios.push_back(o.ratio);
    sds_mm.push_back(1e3 * o.result.standard_deviation(3)), sds_deg.push_back(o.result.standard_deviation(2));
  }
  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
  void print(int sites) const {
    std::printf("%d sites: %d accepted (%d within 2 cm and 0.01 deg, %d off by more than 5 cm), %d refused (%.0f%%); "
                "error within 3 sd on %d of %d accepted (%.0f%%)\n",
                sites, accepted, within_2cm, off_5cm, refused, 100.0 * refused / std::max(1, sites), covered, accepted,
                100.0 * covered / std::max(1, accepted));
    std::printf("medians over the accepted: error %.2f mm, %.4f deg (largest %.4f); sd x %.2f mm, yaw %.4f deg; error / sd "
                "(max) %.2f (largest %.2f); %d refitted on more samples; CPU %.1f s a site (median; total %.0f s)\n",
                median(errors_mm), median(errors_deg),
                errors_deg.empty() ? 0.0 : *std::max_element(errors_deg.begin(), errors_deg.end()), median(sds_mm),
                median(sds_deg), median(ratios), ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end()),
                denser, median(cpus), std::accumulate(cpus.begin(), cpus.end(), 0.0));
  }
};

}  // namespace

int runRepetitiveSites(int argc, char** argv) {
  const int sites = argc > 2 ? std::atoi(argv[2]) : 50;
  const int first = argc > 3 ? std::atoi(argv[3]) : 1;
  // --single: the ablation, what align did before issue 18 (one search, its best motion, no check).
  const bool single = argc > 4 && std::string(argv[4]) == "--single";
  // --detail: each motion's error in its standard deviations, and the fit from the truth on the true mask.
  const bool detail = argc > 4 && std::string(argv[4]) == "--detail";
  // --truth: only that fit from the truth (what the formulation itself leaves, no search, no mask).
  const bool truth_only = argc > 4 && std::string(argv[4]) == "--truth";
  // --truth MAX [MIN [STOP]]: planes over MAX centroids; with MIN, grown from MIN to MAX.
  PlaneSupport planes;
  if (truth_only && argc > 5) planes.largest = planes.smallest = std::atoi(argv[5]);
  if (truth_only && argc > 6) planes.smallest = std::atoi(argv[6]);
  if (truth_only && argc > 7) planes.stop_sigmas = std::atof(argv[7]);
  reg::AlignmentOptions options;
  // --samples N (anywhere after the seed): the fine fit's samples per date (the ablation of how much of the
  // stable space it measures; RobustPointToPlaneIcp::Options::target_points).
  for (int k = 4; k + 1 < argc; ++k)
    if (std::string(argv[k]) == "--samples")
      planes.samples = options.fine_options.target_points = std::size_t(std::atol(argv[k + 1]));
  // --max-fine-samples N: AlignmentOptions::max_fine_samples (0: never a denser refit; the default 160000).
  for (int k = 4; k + 1 < argc; ++k)
    if (std::string(argv[k]) == "--max-fine-samples") options.max_fine_samples = std::size_t(std::atol(argv[k + 1]));
  if (single) options.searches = 1, options.hypotheses = 1, options.check_precision = false;
  // --and-base: a site the rule refitted on more samples is aligned again without (max_fine_samples 0),
  // and both tallies printed: the ablation on the same sites, at the cost of a second run only there.
  bool and_base = false;
  for (int k = 4; k < argc; ++k) and_base = and_base || std::string(argv[k]) == "--and-base";
  Tally tally, base;
  std::printf("| seed | changed | result | translation error (mm) | rotation error (deg) | error / sd (max) | time (s) | note |\n");
  std::printf("|---:|---:|---|---:|---:|---:|---:|---|\n");
  for (int seed = first; seed < first + sites; ++seed) {
    test::RepetitiveSiteOptions o;
    o.seed = std::uint32_t(seed);
    const test::RepetitivePair pair = test::makeRepetitivePair(o);
    std::fprintf(stderr, "%s\n", pair.layout.c_str());
    if (truth_only) {
      std::printf("| %d |\n", seed);
      fitOnTrueMask(pair, planes);
      std::fflush(stdout);
      continue;
    }
    const Outcome got = alignSite(pair, options, seed, detail ? &planes : nullptr, "");
    tally.add(got, options);
    if (and_base && got.accepted && got.result.fine_samples > options.fine_options.target_points) {
      reg::AlignmentOptions without = options;
      without.max_fine_samples = 0;
      base.add(alignSite(pair, without, seed, nullptr, " (base)"), without);
    } else {
      base.add(got, options);
    }
    std::fflush(stdout);
  }
  std::printf("\n");
  tally.print(sites);
  if (and_base) {
    std::printf("without the denser refit (max_fine_samples 0), the same sites:\n");
    base.print(sites);
  }
  return 0;
}

}  // namespace volchange::bench
