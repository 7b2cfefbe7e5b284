// The dense matcher on a real Strecha set (fountain-P11, Herz-Jesus-P25, ...) with its true cameras:
//  1. halves: the even and the odd images densified apart; the median cloud-to-cloud distance (nearest
//     neighbour, each way) between the two clouds, in ground sampling distances (GSD: the densify summaries'
//     median depth over the working focal length). Must be <= 1 GSD.
//  2. object: a textured wall painted into the odd images through the true cameras (half way from the
//     cameras to the scene, covering ~--coverage of their area), the odd images densified again; its points'
//     median distance to its plane in GSD on the wall (<= 1), and the fraction of its area seen by at least
//     3 odd images with a point within 2 GSD (>= 90%).
//  3. change: the comparator (what `volchange detect` runs) between the even cloud and the odd cloud with the
//     wall, both turned upright (the set's frame has no vertical axis; survey clouds do): the fraction of the
//     wall's points flagged as change (found as added), and of the even points the wall hides from the odd
//     images (framed by 3 of them, seen past the wall by fewer), the fraction flagged (must stay at the rate
//     of the rest: the surfaces it hides are missing data, not removal); and the even against the odd cloud
//     without the wall, where nothing changed: the fraction of each flagged.
//
//   bench_densify_strecha SHARED/data/strecha/SET [--work DIR] [--max-image-size N] [--threads N]
//       [--coverage F] [--depth-fraction F] [--seed N] [--wall-only | --halves-only]
//       [--ncc-window-radius N] [--ncc-window-step N] [--iterations N] [--min-views N]
//       [--max-reprojection-error PX] [--max-window-scale N] [--max-self-similarity F]
//
// --wall-only densifies only the odd images with the wall (check 2): the short loop for tuning the matcher;
// --halves-only runs check 1 alone.
// The last seven override the matcher's defaults (DensifyOptions) for an ablation.
//
// Measured 2026-12-25 (machine shared, load 12-29 on 2 cores, nice), fountain-P11 --wall-only: the painted wall
// (value noise whose finest cell is ~8 px at 1600 px: a ramp in a 9 x 9 window) at 1200 px covered 76.4% within
// 2 GSD with the fixed window (77.3% with a 2 px reprojection check: not the cause), 96.5% with the per-pixel
// window scale (DensifyOptions::ncc_max_window_scale 4), 0.50 GSD from its plane, 134 / 138 s CPU; at the
// default 1600 px 94.4% covered (72.9% before), 0.666 GSD from its plane, 265 s CPU, 0.50 GB peak.
// --halves-only at 512 px: fountain-P11 0.490 / 0.448 GSD (55 s CPU), Herz-Jesus-P25 0.466 / 0.440 GSD (130 s CPU).
// Herz-Jesus-P25 --wall-only at the default 1600 px (load 18, --threads 2): 0.582 GSD from its plane, 99.9% covered
// within 2 GSD, 704 s CPU, 1.08 GB peak.
// The change case, fountain-P11 at 512 px (--threads 1): the even points the wall hides are seen past it by 2 of
// the 5 odd images (all but 11 of 6568; a point needs 3), by lines of sight 35-70 degrees off their normals
// (median 49), beyond the line of sight's cone; the column's rules flagged them (18.3%, the rest 3.9%). With no
// column evidence for points seen from the side: hidden 3.88%, rest 1.06%, wall found 97.5% (98.4% before),
// no-change halves 0.02 / 0.01% (0.47 / 0.17%); 41 s CPU from the cached depth maps.
// Herz-Jesus-P25 at 512 px, the same before -> after: wall found 96.9% -> 96.9%, hidden 0 of 301 -> 0, rest 1.12%
// -> 0.23%, no-change halves 0.94 / 0.54% -> 0.27 / 0.24%; 84 s CPU from the cached depth maps.
//
// The depth maps are cached in WORK (default /tmp/bench_densify_strecha/SET), so a second run with the same
// options only fuses and measures (dense_checks::measureStrechaSet, which the test also runs). The last line, "TABLE", is one row of the table.

#include <dense_checks/dense_checks.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace volchange;

namespace {

struct Args {
  std::string set_dir, work;
  int max_image_size = 800;
  int threads = 2;
  double coverage = 0.2, depth_fraction = 0.5;
  unsigned seed = 1;
  bool wall_only = false, halves_only = false;
  dense::DensifyOptions densify;
};

Args parseArgs(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(k + " needs a value");
      return argv[++i];
    };
    if (k == "--work") a.work = value();
    else if (k == "--max-image-size") a.max_image_size = std::stoi(value());
    else if (k == "--threads") a.threads = std::stoi(value());
    else if (k == "--coverage") a.coverage = std::stod(value());
    else if (k == "--depth-fraction") a.depth_fraction = std::stod(value());
    else if (k == "--seed") a.seed = static_cast<unsigned>(std::stoul(value()));
    else if (k == "--wall-only") a.wall_only = true;
    else if (k == "--halves-only") a.halves_only = true;
    else if (k == "--ncc-window-radius") a.densify.ncc_window_radius = std::stoi(value());
    else if (k == "--ncc-window-step") a.densify.ncc_window_step = std::stoi(value());
    else if (k == "--iterations") a.densify.patch_match_iterations = std::stoi(value());
    else if (k == "--max-window-scale") a.densify.ncc_max_window_scale = std::stoi(value());
    else if (k == "--max-self-similarity") a.densify.ncc_max_self_similarity = std::stod(value());
    else if (k == "--min-views") a.densify.min_views = std::stoi(value());
    else if (k == "--max-reprojection-error") a.densify.max_reprojection_error_px = std::stod(value());
    else if (!k.empty() && k[0] == '-') throw std::invalid_argument("unknown option " + k);
    else a.set_dir = k;
  }
  if (a.set_dir.empty()) throw std::invalid_argument("usage: bench_densify_strecha SHARED/data/strecha/SET [options]");
  while (a.set_dir.size() > 1 && a.set_dir.back() == '/') a.set_dir.pop_back();
  if (a.work.empty()) a.work = "/tmp/bench_densify_strecha/" + fs::path(a.set_dir).filename().string();
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it comes, into a log file too
  try {
    const Args a = parseArgs(argc, argv);
    dense_checks::StrechaDenseOptions o;
    o.max_image_size = a.max_image_size;
    o.threads = a.threads;
    o.coverage = a.coverage;
    o.depth_fraction = a.depth_fraction;
    o.seed = a.seed;
    if (a.wall_only && a.halves_only) throw std::invalid_argument("--wall-only and --halves-only exclude each other");
    o.halves = !a.wall_only;
    o.change = !a.wall_only && !a.halves_only;
    o.wall = !a.halves_only;
    o.densify = a.densify;
    const double load_before = dense_checks::loadAverage();
    const dense_checks::StrechaDenseReport r = dense_checks::measureStrechaSet(a.set_dir, a.work, o);
    std::printf("%s: %zu even + %zu odd images, max image size %d, %d threads, load %.1f\n", r.set.c_str(),
                r.even_images, r.odd_images, a.max_image_size, a.threads, load_before);
    for (const auto& line : r.densify_reports) std::printf("  %s\n", line.c_str());
    std::printf("halves: GSD %.4f m; median C2C even->odd %.4f m = %.3f GSD, odd->even %.4f m = %.3f GSD (bar 1)\n",
                r.gsd, r.even_to_odd_m, r.even_to_odd_m / r.gsd, r.odd_to_even_m, r.odd_to_even_m / r.gsd);
    std::printf("wall: %.2f x %.2f m, in %zu of %zu odd images, %.1f%% of their pixels on average; GSD on it %.4f m\n",
                r.wall_width, r.wall_height, r.wall_images, r.odd_images, 100.0 * r.wall_pixel_fraction, r.wall_gsd);
    std::printf("wall: %zu points, median distance to its plane %.4f m = %.3f GSD (bar 1); covered within 2 GSD "
                "%.1f%% of %zu samples (bar 90%%)\n",
                r.wall.points, r.wall.median_distance, r.wall.median_distance / r.wall_gsd, 100.0 * r.wall.coverage,
                r.wall.samples);
    std::printf("%s\n%s\n", r.detection_report.c_str(), r.volume_report.c_str());
    const auto rate = [](std::size_t k, std::size_t n) { return n ? 100.0 * double(k) / double(n) : 0.0; };
    std::printf("change: wall points flagged %.1f%% of %zu; even points hidden by the wall flagged %.2f%% of %zu, "
                "the other even points %.2f%% of %zu\n",
                rate(r.on_wall_changed, r.on_wall), r.on_wall, rate(r.hidden_changed, r.hidden), r.hidden,
                rate(r.other_changed, r.other), r.other);
    std::printf("no change: between the halves (no wall) flagged %.2f%% of %zu even, %.2f%% of %zu odd points\n",
                rate(r.halves_even_changed, r.halves_even), r.halves_even, rate(r.halves_odd_changed, r.halves_odd),
                r.halves_odd);
    std::printf("TABLE %s | %d px | halves C2C %.3f / %.3f GSD | wall plane %.3f GSD, covered %.1f%% | wall found "
                "%.1f%%, hidden flagged %.2f%% (rest %.2f%%) | %.0f s, load %.1f\n",
                r.set.c_str(), a.max_image_size, r.even_to_odd_m / r.gsd, r.odd_to_even_m / r.gsd,
                r.wall.median_distance / r.wall_gsd, 100.0 * r.wall.coverage, rate(r.on_wall_changed, r.on_wall),
                rate(r.hidden_changed, r.hidden), rate(r.other_changed, r.other), r.seconds,
                dense_checks::loadAverage());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_densify_strecha: error: %s\n", e.what());
    return 1;
  }
}
