// One large date end to end: a synthetic UAV block of N x N images at 2000 x 1500 px (default 10 x 10 = 100),
// registered with the library's default options, timed stage by stage. The target: under 10 minutes
// on 2 cores.
//
//   bench_registration_large [WORKDIR] [N] [exact|approximate] [MAX_FEATURES]
//
// Images are rendered once into WORKDIR and kept, so that a rerun times the registration alone. Each stage's
// process CPU time is printed beside its wall time: on a machine shared with other work the wall time
// says little, and CPU / 2 is what 2 free cores would take for the stages that run on both.

#include <volchange/registration/synthetic_survey.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <thread>

using namespace volchange::registration;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const std::string work =
      argc > 1 ? argv[1] : (std::filesystem::temp_directory_path() / "volchange-bench-large").string();
  const int n = argc > 2 ? std::atoi(argv[2]) : 10;
  const std::string matcher = argc > 3 ? argv[3] : "approximate";
  SyntheticBlockOptions flight;
  flight.width = 2000;
  flight.height = 1500;
  flight.focal_px = 1750.0;  // the 640 px block's field of view
  flight.rows = flight.cols = n;
  flight.spacing_m = 7.0;    // ~80% forward overlap at 32 m, the footprint staying over the 90 m ground
  flight.supersampling = 1;
  const auto render_start = Clock::now();
  const SyntheticSurvey survey = renderSurvey(work + "/block-" + std::to_string(n), {0.0}, Eigen::Vector3d::Zero(), 2.0,
                                              42u, flight, 2);
  std::printf("%d images %d x %d px rendered or found in %.1f s\n", n * n, flight.width, flight.height,
              std::chrono::duration<double>(Clock::now() - render_start).count());

  ProgressiveImplicitRegistration::Options opt;
  opt.num_threads = 2;
  if (matcher == "exact") opt.matching.matcher = DescriptorMatcher::Exact;
  else if (matcher != "approximate") {
    std::fprintf(stderr, "matcher must be exact or approximate\n");
    return 2;
  }
  if (argc > 4) opt.features.max_features = std::atoi(argv[4]);
  struct Stages {
    std::string current;
    Clock::time_point wall_start = Clock::now();
    std::clock_t cpu_start = std::clock();
    std::map<std::string, std::pair<double, double>> seconds;  // wall, CPU
    void close() {
      if (current.empty()) return;
      seconds[current].first += std::chrono::duration<double>(Clock::now() - wall_start).count();
      seconds[current].second += static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    }
  };
  auto stages = std::make_shared<Stages>();
  opt.progress = [stages](const std::string& s, double) {
    if (s != stages->current) {
      stages->close();
      std::printf("  %s\n", s.c_str());
      std::fflush(stdout);
      stages->current = s;
      stages->wall_start = Clock::now();
      stages->cpu_start = std::clock();
    }
    return true;
  };
  const std::clock_t cpu_start = std::clock();
  ProgressiveImplicitRegistration reg;
  reg.setOptions(opt);
  const DateSummary& s = reg.addDate(survey.dates[0].input);
  stages->close();
  const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::printf("%s\n", s.FullReport().c_str());
  const auto accuracy = accuracyAfterDate1Similarity(reg, survey);
  std::printf("\n%-22s %10s %10s   (bundle adjustment includes PnP and triangulation)\n", "stage", "wall s", "CPU s");
  for (const auto& [name, t] : stages->seconds) std::printf("  %-20s %10.1f %10.1f\n", name.c_str(), t.first, t.second);
  std::printf("%d images at %d px, %s matching, %d features max, %u hardware threads\n", n * n, flight.width,
              matcher.c_str(), opt.features.max_features, std::thread::hardware_concurrency());
  std::printf("registered %d/%d, tie points %d, RMSE %.3f px, total %.1f s wall, %.1f s CPU\n", s.images_registered,
              s.images_given, s.tie_points, s.reprojection_rmse_px, s.seconds, cpu_seconds);
  std::printf("after a similarity to the truth: mean centre error %.4f m, max %.4f m, median rotation %.4f deg (GSD %.4f m)\n",
              accuracy[0].mean_centre_error_m, accuracy[0].max_centre_error_m, accuracy[0].median_rotation_error_deg,
              syntheticGsd(flight));
  return 0;
}
