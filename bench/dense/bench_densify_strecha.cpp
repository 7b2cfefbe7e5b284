// The dense matcher on a real Strecha set (fountain-P11, Herz-Jesus-P25, ...) with its true cameras:
//  1. halves: the even and the odd images densified apart; the median cloud-to-cloud distance (nearest
//     neighbour, each way) between the two clouds, in ground sampling distances (GSD: the densify summaries'
//     median depth over the working focal length). Must be <= 1 GSD.
//  2. object: a textured wall painted into the odd images through the true cameras (half way from the
//     cameras to the scene, covering ~--coverage of their area), the odd images densified again; its points'
//     median distance to its plane in GSD on the wall (<= 1), and the fraction of its area seen by at least
//     3 odd images with a point within 2 GSD (>= 90%).
//  3. change: the comparator (what `volchange detect` runs) between the even cloud and the odd cloud with the
//     wall: the fraction of the wall's points flagged as change (found as added), and of the even points the
//     wall hides from every odd camera that frames them, the fraction flagged (must stay at the rate of the
//     rest: the surfaces it hides are missing data, not removal).
//
//   bench_densify_strecha SHARED/data/strecha/SET [--work DIR] [--max-image-size N] [--threads N]
//       [--coverage F] [--depth-fraction F] [--seed N]
//
// The depth maps are cached in WORK (default /tmp/bench_densify_strecha/SET), so a second run with the same
// options only fuses and measures. The last line, "TABLE", is one row of the table.

#include <dense_checks/dense_checks.h>
#include <strecha/strecha_set.h>

#include <volchange/common/cloud_io.h>
#include <volchange/dense/densify.h>
#include <volchange/filters/pair_change.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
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
    else if (!k.empty() && k[0] == '-') throw std::invalid_argument("unknown option " + k);
    else a.set_dir = k;
  }
  if (a.set_dir.empty()) throw std::invalid_argument("usage: bench_densify_strecha SHARED/data/strecha/SET [options]");
  while (a.set_dir.size() > 1 && a.set_dir.back() == '/') a.set_dir.pop_back();
  if (a.work.empty()) a.work = "/tmp/bench_densify_strecha/" + fs::path(a.set_dir).filename().string();
  return a;
}

struct Dense {
  dense::DensifySummary summary;
  PointCloud cloud;
  std::vector<Eigen::Vector3d> points;  ///< global
};

Dense densifyHalf(const strecha::StrechaSet& set, const std::vector<std::string>& images, const std::string& image_dir,
                  const std::string& out, const Args& a, const ReadOptions& read = ReadOptions{}) {
  dense::DensifyOptions o;
  o.max_image_size = a.max_image_size;
  o.threads = a.threads;
  Dense d;
  d.summary = dense::densify(dense_checks::trueBlock(set, images, image_dir), Eigen::Vector3d::Zero(), out, o);
  std::printf("  %s: %s\n", out.c_str(), d.summary.BriefReport().c_str());
  d.cloud = readCloud(out, read);
  for (std::size_t i = 0; i < d.cloud.size(); ++i) d.points.push_back(d.cloud.global(i));
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it comes, into a log file too
  try {
    const Args a = parseArgs(argc, argv);
    const auto started = std::chrono::steady_clock::now();
    const strecha::StrechaSet set = strecha::readStrechaSet(a.set_dir);
    const auto halves = strecha::splitDates(set, strecha::Split::EvenOdd);
    fs::create_directories(a.work);
    std::printf("%s: %zu even + %zu odd images, max image size %d, %d threads, load %.1f\n", set.name.c_str(),
                halves[0].size(), halves[1].size(), a.max_image_size, a.threads, dense_checks::loadAverage());

    // 1. The two halves.
    const Dense even = densifyHalf(set, halves[0], "", a.work + "/even/dense.ply", a);
    ReadOptions same_shift;
    same_shift.shift = ShiftPolicy::fixed(even.cloud.shift);
    const Dense odd = densifyHalf(set, halves[1], "", a.work + "/odd/dense.ply", a, same_shift);
    const double gsd = 0.5 * (even.summary.median_gsd + odd.summary.median_gsd);
    const double even_to_odd = dense_checks::median(dense_checks::nearestDistances(even.points, odd.points));
    const double odd_to_even = dense_checks::median(dense_checks::nearestDistances(odd.points, even.points));
    std::printf("halves: GSD %.4f m; median C2C even->odd %.4f m = %.3f GSD, odd->even %.4f m = %.3f GSD (bar 1)\n",
                gsd, even_to_odd, even_to_odd / gsd, odd_to_even, odd_to_even / gsd);

    // 2. The wall painted into the odd images.
    const strecha::PlanarObject wall = strecha::wallInFrontOfScene(set, halves[1], a.coverage, a.depth_fraction, a.seed);
    const strecha::RenderedImages rendered = strecha::renderObjectIntoImages(set, wall, halves[1], a.work + "/images_wall");
    double mean_coverage = 0.0;
    for (const auto& [name, c] : rendered.coverage) mean_coverage += c / static_cast<double>(rendered.coverage.size());
    std::printf("wall: %.2f x %.2f m, in %zu of %zu odd images, %.1f%% of their pixels on average\n",
                wall.faces[0].width, wall.faces[0].height, rendered.painted.size(), halves[1].size(),
                100.0 * mean_coverage);
    const Dense with_wall = densifyHalf(set, halves[1], rendered.image_dir, a.work + "/odd_wall/dense.ply", a, same_shift);
    const auto odd_cameras = dense_checks::camerasOf(set, halves[1]);
    const double wall_gsd = dense_checks::gsdOnFace(wall.faces[0], odd_cameras, a.max_image_size);
    const dense_checks::FaceCheck face = dense_checks::checkFace(with_wall.points, wall.faces[0], 10.0 * wall_gsd,
                                                                 wall_gsd, 2.0 * wall_gsd, odd_cameras, 3);
    std::printf("wall: GSD on it %.4f m; %zu points, median distance to its plane %.4f m = %.3f GSD (bar 1); "
                "covered within 2 GSD %.1f%% of %zu samples (bar 90%%)\n",
                wall_gsd, face.points, face.median_distance, face.median_distance / wall_gsd, 100.0 * face.coverage,
                face.samples);

    // 3. The change between the even cloud and the odd one with the wall.
    PairChangeOptions change_options;
    change_options.detection.threads = change_options.volume.threads = a.threads;
    const PairChange change = comparePair(even.cloud, with_wall.cloud, change_options);
    std::printf("%s\n%s\n", change.detection.BriefReport().c_str(), change.volume.BriefReport().c_str());
    const Eigen::Vector3d n = wall.faces[0].normal().normalized();
    std::size_t on_wall = 0, on_wall_changed = 0;
    for (std::size_t i = 0; i < with_wall.points.size(); ++i) {
      const Eigen::Vector3d d = with_wall.points[i] - wall.faces[0].origin;
      const double s = d.dot(wall.faces[0].u), t = d.dot(wall.faces[0].v);
      if (s < 0.0 || t < 0.0 || s > wall.faces[0].width || t > wall.faces[0].height || std::abs(d.dot(n)) > 10.0 * wall_gsd)
        continue;
      ++on_wall;
      on_wall_changed += change.target_changed[i] ? 1 : 0;
    }
    const auto hidden = dense_checks::hiddenByObject(even.points, wall, odd_cameras);
    std::size_t hidden_count = 0, hidden_changed = 0, other = 0, other_changed = 0;
    for (std::size_t i = 0; i < hidden.size(); ++i) {
      (hidden[i] ? hidden_count : other) += 1;
      (hidden[i] ? hidden_changed : other_changed) += change.reference_changed[i] ? 1 : 0;
    }
    const double found = on_wall ? double(on_wall_changed) / on_wall : 0.0;
    const double hidden_rate = hidden_count ? double(hidden_changed) / hidden_count : 0.0;
    const double other_rate = other ? double(other_changed) / other : 0.0;
    std::printf("change: wall points flagged %.1f%% of %zu; even points hidden by the wall flagged %.2f%% of %zu, "
                "the other even points %.2f%% of %zu\n",
                100.0 * found, on_wall, 100.0 * hidden_rate, hidden_count, 100.0 * other_rate, other);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("TABLE %s | %d px | halves C2C %.3f / %.3f GSD | wall plane %.3f GSD, covered %.1f%% | wall found "
                "%.1f%%, hidden flagged %.2f%% (rest %.2f%%) | %.0f s, load %.1f\n",
                set.name.c_str(), a.max_image_size, even_to_odd / gsd, odd_to_even / gsd,
                face.median_distance / wall_gsd, 100.0 * face.coverage, 100.0 * found, 100.0 * hidden_rate,
                100.0 * other_rate, seconds, dense_checks::loadAverage());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_densify_strecha: error: %s\n", e.what());
    return 1;
  }
}
