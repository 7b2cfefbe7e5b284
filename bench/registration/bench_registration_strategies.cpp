// Progressive vs joint vs independent-GPS registration on the synthetic demolition survey, as the
// fraction of the building removed between the two dates grows.
//
//   bench_registration_strategies [WORKDIR] [FRACTION ...]     (default fractions 0.2 0.5 0.8)

#include <volchange/registration/synthetic_survey.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

using namespace volchange::registration;

int main(int argc, char** argv) {
  const std::string work =
      argc > 1 ? argv[1] : (std::filesystem::temp_directory_path() / "volchange-bench-strategies").string();
  std::vector<double> fractions;
  for (int i = 2; i < argc; ++i) fractions.push_back(std::atof(argv[i]));
  if (fractions.empty()) fractions = {0.2, 0.5, 0.8};
  std::printf("%-10s %-18s %12s %12s %12s %8s %10s\n", "removed", "strategy", "mean C err", "max C err", "median R",
              "reg.", "seconds");
  for (double f : fractions) {
    char folder[64];
    std::snprintf(folder, sizeof folder, "/removed-%.2f", f);
    const SyntheticSurvey survey = renderSurvey(work + folder, {0.0, f}, Eigen::Vector3d(2.0, 0.0, 0.0), 2.0, 42u);
    for (auto strategy : {RegistrationStrategy::Progressive, RegistrationStrategy::JointAdjustment,
                          RegistrationStrategy::IndependentGps}) {
      ProgressiveImplicitRegistration reg;
      ProgressiveImplicitRegistration::Options opt;
      opt.strategy = strategy;
      opt.features.max_features = 2000;
      opt.neighbours_within = opt.neighbours_across = 6;
      reg.setOptions(opt);
      double seconds = 0.0;
      for (const auto& d : survey.dates) seconds += reg.addDate(d.input).seconds;
      const auto acc = accuracyAfterDate1Similarity(reg, survey);
      std::printf("%-10.2f %-18s %10.4f m %10.4f m %8.4f deg %4d/%-3zu %10.1f\n", f, strategyName(strategy),
                  acc[1].mean_centre_error_m, acc[1].max_centre_error_m, acc[1].median_rotation_error_deg,
                  acc[1].registered, survey.dates[1].truth.size(), seconds);
      std::fflush(stdout);
    }
  }
  std::printf("(date-2 errors after aligning date 1 to the truth; GSD %.4f m)\n", syntheticGsd(SyntheticBlockOptions()));
  return 0;
}
