// `volchange run` from images to volumes on a rendered survey with known removals: the longer variant of
// tests/run (more dates, larger images, the crate moved, other seeds). Renders the survey (cached in WORK),
// runs the volchange executable beside this one as a user would, and compares every interval's removed and
// added volume with the volumes of the scene's boxes.
//
//   bench_run_survey [--work DIR] [--fractions 0,0.3,0.55] [--crate-offset X] [--width PX] [--gps-sigma M]
//       [--seed N] [--flight-seed N] [--threads N] [--max-image-size PX]
//
// --width scales the block (height 3/4 of it, focal length with it, so the same ground is seen at a finer
// GSD). The last lines, "TABLE", are one row per interval: removed and added, measured against true, and
// the seconds of the run, and whether each 95% interval holds the true volume.
//
// Measured 2026-12-25 on the survey of tests/run (seed 17, fractions 0,0.3, crate in place, 640 px; that test's
// options: --threads 2 --max-features 1200 --neighbours 6 --focal-px 582 --max-image-size 640 --gps-sigma 0.05):
// removed 803.4 m3 against 777.6 (+3.3%), 95% 781.2-820.1: it misses the truth by 3.6 m3. Where: per side of
// the demolished part, measured minus true, the east facade +14.0 m3, the south +10.0, the north +0.5, the cut
// -1.7, the inside +0.7. The dense cloud's roof ends within 2.4 cm of the true edges (east 11.976 m for 12),
// but the ground at a facade's foot is matched in too few views (presumably the wall hides it from the cameras beyond; a point
// needs 3): next to the east facade 5 ground points in the first 10 cm for 120 in each 10 cm beyond, a sparse
// patch 0.1-0.45 m wide. Its samples take the roof's edge as their nearest point from 1 to 2 spacings away
// (spacing 8.5 cm) and the footprint grows by half the patch, a bias the interval's edge part (an edge placed
// within one spacing) and its unseen part (samples beyond two spacings) both leave out. The noise is not the
// cause: 2.7 mm per date, 0.8 m3 of random sigma. Not in the interval either: the datum's scale (the GPS
// centroid and scale of date 1's 12 priors, 5 cm each, spread 13.0 m rms: 0.11% scale, 2.6 m3 of volume, 1 sigma).

#include <dense_checks/dense_checks.h>

#include <volchange/registration/synthetic_survey.h>
#include <volchange/registration/synthetic_survey_volumes.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace volchange::registration;
namespace dense_checks = volchange::dense_checks;

namespace {

std::vector<double> parseList(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(std::stod(cell));
  return out;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it comes, into a log file too
  try {
    std::string work = "/tmp/bench_run_survey";
    std::vector<double> fractions = {0.0, 0.3, 0.55};
    double crate_offset = 2.0, gps_sigma = 0.05;
    int width = 640, threads = 2, max_image_size = 0;
    unsigned seed = 5, flight_seed = 0;
    for (int i = 1; i < argc; ++i) {
      const std::string k = argv[i];
      const auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
        return argv[++i];
      };
      if (k == "--work") work = value();
      else if (k == "--fractions") fractions = parseList(value());
      else if (k == "--crate-offset") crate_offset = std::stod(value());
      else if (k == "--width") width = std::stoi(value());
      else if (k == "--gps-sigma") gps_sigma = std::stod(value());
      else if (k == "--seed") seed = static_cast<unsigned>(std::stoul(value()));
      else if (k == "--flight-seed") flight_seed = static_cast<unsigned>(std::stoul(value()));
      else if (k == "--threads") threads = std::stoi(value());
      else if (k == "--max-image-size") max_image_size = std::stoi(value());
      else throw std::invalid_argument("unknown option " + k);
    }
    if (fractions.size() < 2) throw std::invalid_argument("--fractions needs at least two dates");
    SyntheticBlockOptions flight;
    flight.focal_px *= static_cast<double>(width) / flight.width;
    flight.width = width;
    flight.height = width * 3 / 4;
    flight.seed = flight_seed;
    flight.supersampling = width > 1200 ? 1 : 2;
    std::ostringstream name;
    name << work << "/survey_w" << width << "_s" << seed << "_f" << flight_seed << "_c" << crate_offset;
    const std::string root = name.str();
    const auto t0 = std::chrono::steady_clock::now();
    const SyntheticSurvey survey =
        renderSurvey(root, fractions, Eigen::Vector3d(crate_offset, 0.0, 0.0), gps_sigma, seed, flight, threads);
    std::printf("survey: %zu dates of %zu images %dx%d, GSD %.3f m, GPS sigma %.3f m (rendered in %.0f s)\n",
                survey.dates.size(), survey.dates[0].truth.size(), flight.width, flight.height, syntheticGsd(flight),
                gps_sigma, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

    const std::string manifest = root + "/manifest.csv";
    {
      std::ofstream m(manifest);
      m << "date,images,priors\n";
      for (std::size_t d = 0; d < survey.dates.size(); ++d) {
        char date[32];
        std::snprintf(date, sizeof date, "2024-%02zu-01", d + 1);
        m << date << "," << survey.dates[d].folder << "," << survey.dates[d].priors_csv << "\n";
      }
    }
    const std::string out = root + "/run";
    const std::string volchange = (fs::canonical("/proc/self/exe").parent_path() / "volchange").string();
    std::ostringstream command;
    command << quoted(volchange) << " run " << quoted(manifest) << " -o " << quoted(out) << " --threads " << threads
            << " --focal-px " << flight.focal_px * 1.04 << " --gps-sigma " << gps_sigma << " --max-image-size "
            << max_image_size << " -q";
    std::printf("%s\n", command.str().c_str());
    const auto t1 = std::chrono::steady_clock::now();
    const int status = std::system(command.str().c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    if (status != 0) throw std::runtime_error("volchange run failed (status " + std::to_string(status) + ")");

    std::ifstream in(out + "/volumes.json");
    const auto volumes = nlohmann::json::parse(in);
    for (std::size_t i = 0; i < volumes["intervals"].size(); ++i) {
      const auto& v = volumes["intervals"][i];
      const SyntheticVolumeChange truth = syntheticVolumeChange(survey, static_cast<int>(i), static_cast<int>(i) + 1);
      const double removed = v["removed_m3"].get<double>(), added = v["added_m3"].get<double>();
      // Whether each 95% interval holds the true volume: a volume that may be wrong must say so.
      const auto interval = [&](const char* key, double t) {
        const double lo = v[key][0].get<double>(), hi = v[key][1].get<double>();
        char text[96];
        std::snprintf(text, sizeof text, "95%% %.1f-%.1f %s", lo, hi, t >= lo && t <= hi ? "holds it" : "MISSES it");
        return std::string(text);
      };
      std::printf("TABLE w%d seed %u | %s -> %s | removed %.1f m3, true %.1f (%+.1f%%), %s | added %.1f m3, true %.1f, "
                  "%s | %.0f s, %d threads, load %.1f\n",
                  width, seed, v["from"].get<std::string>().c_str(), v["to"].get<std::string>().c_str(), removed,
                  truth.removed_m3, truth.removed_m3 > 0 ? 100.0 * (removed / truth.removed_m3 - 1.0) : 0.0,
                  interval("removed_m3_ci95", truth.removed_m3).c_str(), added, truth.added_m3,
                  interval("added_m3_ci95", truth.added_m3).c_str(), seconds, threads, dense_checks::loadAverage());
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_run_survey: error: %s\n", e.what());
    return 1;
  }
}
