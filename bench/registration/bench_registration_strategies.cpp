// Progressive vs joint vs independent-GPS registration on the synthetic demolition survey, as the
// fraction of the building removed between the two dates grows, over several flights (seeds: other
// stations, headings and GPS noise over the same site).
//
//   bench_registration_strategies [WORKDIR] [SEEDS] [FRACTION ...] [progressive] [joint] [independent-gps]
//                                 [focal-truth|date2-focal-truth] [moved:DX,DY,DZ] [checks]
//                                 (default 3 seeds, fractions 0.2 0.5 0.8, all three strategies)
//
// moved:DX,DY,DZ makes the demolished part re-appear displaced by that many metres with its texture
// (SyntheticSceneOptions::demolished_part_offset): change whose tie points agree with each other but not
// with date 1. "checks" is what the date-2 pose checks did: images re-estimated / not registered; each
// date-2 image off the truth by more than 5 GSD is listed below its row with its prior distance and note;
// "checks" lists what the pose checks measured on every date-2 image (its tie points that its date-mates
// triangulate and those that agree with its final pose, the same for the fixed date's anchors) and its
// error against the truth.
//
// focal-truth starts every date at its true focal length and holds it there, date2-focal-truth the dates
// after the first only; the rest of the calibration is still self-calibrated. They tell how much of a
// date's shared shift comes from focal lengths trading off against the flying height ("f1", "f2": the
// estimated focal lengths' relative errors).
//
// Besides the date-2 camera errors after aligning date 1 to the truth (which carry date 1's own error),
// "d2 rel. C" is what a change detection between the dates sees: the error of each date-2 centre relative
// to its nearest date-1 centre (DateAccuracy::mean_relative_centre_error_m).

#include <volchange/registration/synthetic_survey.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

using namespace volchange::registration;

namespace {

struct Spread {
  std::vector<double> values;
  double mean() const {
    double s = 0.0;
    for (double v : values) s += v;
    return values.empty() ? 0.0 : s / values.size();
  }
  double sd() const {
    if (values.size() < 2) return 0.0;
    const double m = mean();
    double s = 0.0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / (values.size() - 1));
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string work =
      argc > 1 ? argv[1] : (std::filesystem::temp_directory_path() / "volchange-bench-strategies").string();
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 3;
  std::vector<double> fractions;
  std::vector<RegistrationStrategy> strategies;
  int first_true_focal = -1;  // the first date whose focal length is held at the truth
  bool list_checks = false;
  SyntheticSceneOptions scene;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "focal-truth") first_true_focal = 0;
    else if (a == "date2-focal-truth") first_true_focal = 1;
    else if (a == "checks") list_checks = true;
    else if (a == "progressive") strategies.push_back(RegistrationStrategy::Progressive);
    else if (a == "joint") strategies.push_back(RegistrationStrategy::JointAdjustment);
    else if (a == "independent-gps") strategies.push_back(RegistrationStrategy::IndependentGps);
    else if (a.rfind("moved:", 0) == 0) {
      Eigen::Vector3d& o = scene.demolished_part_offset;
      if (std::sscanf(a.c_str() + 6, "%lf,%lf,%lf", &o.x(), &o.y(), &o.z()) != 3) {
        std::fprintf(stderr, "bench_registration_strategies: %s is not moved:DX,DY,DZ\n", a.c_str());
        return 1;
      }
    }
    else fractions.push_back(std::atof(argv[i]));
  }
  if (fractions.empty()) fractions = {0.2, 0.5, 0.8};
  if (strategies.empty())
    strategies = {RegistrationStrategy::Progressive, RegistrationStrategy::JointAdjustment, RegistrationStrategy::IndependentGps};
  if (first_true_focal >= 0) std::printf("focal length held at the truth from date %d on\n", first_true_focal + 1);
  const Eigen::Vector3d& moved = scene.demolished_part_offset;
  if (!moved.isZero())
    std::printf("the demolished part re-appears displaced by %.2f %.2f %.2f m\n", moved.x(), moved.y(), moved.z());
  std::map<std::pair<double, int>, Spread> mean_error, relative_error, date1_error;
  std::printf("%-8s %-5s %-16s %12s %12s %12s %12s %12s %8s %7s %8s  %s\n", "removed", "seed", "strategy", "d2 mean C",
              "d2 max C", "d2 median R", "d2 rel. C", "d1 mean C", "reg.", "checks", "seconds",
              "d2 mean offset x y z (mm), f1 f2 (%)");
  for (double f : fractions)
    for (int seed = 0; seed < seeds; ++seed) {
      char folder[96];
      if (moved.isZero()) std::snprintf(folder, sizeof folder, "/removed-%.2f-seed-%d", f, seed);
      else
        std::snprintf(folder, sizeof folder, "/moved-%.2f-%.2f-%.2f-%.2f-seed-%d", moved.x(), moved.y(), moved.z(), f, seed);
      SyntheticBlockOptions flight;
      flight.seed = static_cast<unsigned>(seed);
      const SyntheticSurvey survey =
          renderSurvey(work + folder, {0.0, f}, Eigen::Vector3d(2.0, 0.0, 0.0), 2.0, 42u + seed, flight, 2, scene);
      for (std::size_t k = 0; k < strategies.size(); ++k) {
        ProgressiveImplicitRegistration reg;
        ProgressiveImplicitRegistration::Options opt;
        opt.strategy = strategies[k];
        opt.features.max_features = 2000;
        opt.neighbours_within = opt.neighbours_across = 6;
        reg.setOptions(opt);
        double seconds = 0.0;
        for (std::size_t d = 0; d < survey.dates.size(); ++d) {
          DateInput input = survey.dates[d].input;
          if (first_true_focal >= 0 && static_cast<int>(d) >= first_true_focal) {
            // The joint strategy then holds date 1's focal at its date-1 estimate too: it is left as it is.
            opt.reconstruction.bundle.refine_focal = false;
            reg.setOptions(opt);
            for (std::size_t i = 0; i < input.images.size(); ++i)
              input.images[i].focal_px = survey.dates[d].truth[i].intrinsics.atOriginalSize().focal();
          }
          seconds += reg.addDate(input).seconds;
        }
        Similarity date1_to_truth;
        const auto acc = accuracyAfterDate1Similarity(reg, survey, &date1_to_truth);
        mean_error[{f, static_cast<int>(k)}].values.push_back(acc[1].mean_centre_error_m);
        relative_error[{f, static_cast<int>(k)}].values.push_back(acc[1].mean_relative_centre_error_m);
        date1_error[{f, static_cast<int>(k)}].values.push_back(acc[0].mean_centre_error_m);
        const Eigen::Vector3d offset_mm = 1000.0 * acc[1].mean_centre_offset_m;
        auto focalError = [&](int d) {
          return 100.0 * (reg.date(d).cameras.front().intrinsics.atOriginalSize().focal() /
                              survey.dates[d].truth.front().intrinsics.atOriginalSize().focal() - 1.0);
        };
        const PoseCheckResult& checks = reg.summaries()[1].checks;
        std::printf("%-8.2f %-5d %-16s %10.4f m %10.4f m %8.4f deg %10.4f m %10.4f m %4d/%-3zu %3d/%-3d %8.1f  %.1f %.1f %.1f, %+.3f %+.3f\n", f,
                    seed, strategyName(strategies[k]), acc[1].mean_centre_error_m, acc[1].max_centre_error_m,
                    acc[1].median_rotation_error_deg, acc[1].mean_relative_centre_error_m, acc[0].mean_centre_error_m,
                    acc[1].registered, survey.dates[1].truth.size(), checks.re_estimated, checks.unregistered, seconds, offset_mm.x(), offset_mm.y(), offset_mm.z(), focalError(0), focalError(1));
        const double gsd = syntheticGsd(flight);
        auto errorOf = [&](const BlockImage& im) {
          for (std::size_t i = 0; i < survey.dates[1].truth.size(); ++i)
            if (survey.dates[1].input.images[i].name == im.name)
              return (date1_to_truth.apply(im.pose.centre()) - survey.dates[1].truth[i].pose.centre()).norm();
          return -1.0;
        };
        const auto& images = reg.date(1).images;
        for (const auto& im : images) {
          const double e = errorOf(im);
          if (im.registered && e > 5.0 * gsd)
            std::printf("    %s off by %.3f m, %.2f m from its prior: %s\n", im.name.c_str(), e,
                        (im.pose.centre() - im.prior.centre).norm(), im.note.empty() ? "no note" : im.note.c_str());
          else if (!im.registered)
            std::printf("    %s not registered (pose %.3f m off): %s\n", im.name.c_str(), e, im.note.c_str());
        }
        if (!reg.summaries()[1].consensus.message.empty()) std::printf("    %s\n", reg.summaries()[1].consensus.message.c_str());
        if (list_checks)
          for (const auto& c : checks.images)
            for (const auto& im : images)
              if (im.name == c.name)
                std::printf("      %s: date-mates %d/%d (%d with their PnP pose), anchors %d/%d, prior %.2f m, %s, off %.3f m\n",
                            c.name.c_str(), c.neighbour_agreeing, c.neighbour_points, c.neighbour_agreeing_other_pose,
                            c.anchor_agreeing, c.anchor_points,
                            c.prior_distance_m, c.verdict.c_str(), errorOf(im));
        std::fflush(stdout);
      }
    }
  const double gsd = syntheticGsd(SyntheticBlockOptions());
  std::printf("\nover %d seeds, mean +- sd (GSD %.4f m): date-2 mean centre error after aligning date 1 to the truth,\n"
              "the same relative to the nearest date-1 centre, and date 1's own mean centre error\n",
              seeds, gsd);
  std::printf("%-8s %-16s %22s %22s %22s\n", "removed", "strategy", "date 2", "date 2 rel. date 1", "date 1");
  for (double f : fractions)
    for (std::size_t k = 0; k < strategies.size(); ++k) {
      const Spread& e = mean_error[{f, static_cast<int>(k)}];
      const Spread& r = relative_error[{f, static_cast<int>(k)}];
      const Spread& e1 = date1_error[{f, static_cast<int>(k)}];
      std::printf("%-8.2f %-16s %9.4f +- %.4f m %9.4f +- %.4f m %9.4f +- %.4f m\n", f, strategyName(strategies[k]),
                  e.mean(), e.sd(), r.mean(), r.sd(), e1.mean(), e1.sd());
    }
  return 0;
}
