// bench_densify: issue 19's bars for `volchange densify`.
//
//  bench_densify rendered [--root DIR] [--width W] [--max-image-size PX] [--seeds a,b,..] [--poses-only]
//                         [--threads J] [--iterations N] [--report]
//    The synthetic site (registration/synthetic_uav_block.h) flown with flight seed s (another flight over
//    the same site: stations and headings differ), rendered at W x 3W/4, densified from its true cameras
//    (tie points: true surface points seen twice; --poses-only: none). Per seed: median and 90th-percentile
//    distance to the true surface in GSD (flying height / focal length at the working size), the share of
//    the visible textured surface (seen by 3 cameras) with a point within 2 GSD, points, seconds.
//    Bars: median <= 0.5 GSD, completeness >= 90%.
//  bench_densify strecha --set DIR [--first N] [--max-image-size PX] [--threads J] [--out DIR]
//    The first N images of a Strecha set with their true cameras (gt_dense_cameras/*.camera) written as a
//    COLMAP text model and densified: seconds and points (measure peak memory with /usr/bin/time -v).
//    Bar (15 images of 3072 x 2048 at the default size): <= 10 min on 2 cores, <= 4 GB.
// Measured 2026-12-25 (machine shared, load 14-32 on 2 cores, nice): rendered --width 640 --seeds 1,2 (no
// resampling): 0.050 / 0.049 GSD median, 91.6% / 93.2% within 2 GSD, 226 s CPU for both, 346 MB peak;
// --width 320 --seeds 3 --poses-only: 0.048 GSD, 94.9%. strecha Herz-Jesus-P25 --first 15 --threads 2
// (1600 x 1067): 15 images used, 6.6 M points, 871 s user + 6 s system CPU (56:53 wall at 25% of the
// cores), peak RSS 1.45 GB. With the per-pixel window scale (ncc_max_window_scale 4): rendered --width 640
// --seeds 1,2: 0.045 / 0.044 GSD median, 92.5% / 93.7% within 2 GSD, 239 s CPU for both, 345 MB peak.

#include <volchange/common/cloud_io.h>
#include <volchange/dense/densify.h>
#include <volchange/dense/synthetic_dense_accuracy.h>
#include <volchange/registration/colmap_text.h>
#include <volchange/registration/synthetic_survey.h>

#include <strecha/strecha_set.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using namespace volchange;
using namespace volchange::registration;

namespace {

std::map<std::string, std::string> parseArgs(int argc, char** argv, int first) {
  std::map<std::string, std::string> a;
  for (int i = first; i < argc; ++i) {
    std::string k = argv[i];
    if (k.rfind("--", 0) != 0) throw std::runtime_error("unexpected argument " + k);
    k = k.substr(2);
    if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) a[k] = argv[++i];
    else a[k] = "1";
  }
  return a;
}

std::string get(const std::map<std::string, std::string>& a, const std::string& k, const std::string& d) {
  const auto it = a.find(k);
  return it == a.end() ? d : it->second;
}

ImageBlock blockOf(const std::vector<SyntheticCamera>& cameras, const std::vector<std::string>& names) {
  ImageBlock block;
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    block.cameras.push_back({cameras[i].intrinsics, 0, false, std::nullopt});
    BlockImage im;
    im.name = names[i];
    im.camera = static_cast<int>(i);
    im.pose = cameras[i].pose;
    im.registered = true;
    block.images.push_back(im);
  }
  return block;
}

int rendered(const std::map<std::string, std::string>& a) {
  const int width = std::stoi(get(a, "width", "640"));
  const std::string root = get(a, "root", "/tmp/bench_densify_rendered");
  dense::DensifyOptions options;
  options.max_image_size = std::stoi(get(a, "max-image-size", std::to_string(options.max_image_size)));
  options.threads = std::stoi(get(a, "threads", "0"));
  options.patch_match_iterations = std::stoi(get(a, "iterations", std::to_string(options.patch_match_iterations)));
  options.use_depth_cache = false;
  const bool poses_only = a.count("poses-only") > 0;
  std::vector<unsigned> seeds;
  {
    std::stringstream s(get(a, "seeds", "1,2,3"));
    std::string item;
    while (std::getline(s, item, ',')) seeds.push_back(static_cast<unsigned>(std::stoul(item)));
  }
  std::printf("seed  images  working    points  median_gsd  p90_gsd  complete_2gsd  seconds  bars\n");
  int failures = 0;
  for (unsigned seed : seeds) {
    SyntheticBlockOptions flight;
    flight.width = width;
    flight.height = width * 3 / 4;
    flight.focal_px = 0.875 * width;
    flight.seed = seed;
    flight.supersampling = width >= 1600 ? 1 : 2;
    const std::string dir = root + "/w" + std::to_string(width) + "_s" + std::to_string(seed);
    const SyntheticSurvey survey = renderSurvey(dir, {0.0}, Eigen::Vector3d::Zero(), 0.0, 1, flight);
    const SyntheticScene scene = SyntheticScene::demolition(survey.scene, 0.0);
    const auto& cams = survey.dates[0].truth;
    std::vector<std::string> names;
    for (const auto& im : survey.dates[0].input.images) names.push_back(im.name);
    ImageBlock block = blockOf(cams, names);
    for (auto& im : block.images) im.path = survey.dates[0].folder + "/" + im.name;
    if (!poses_only)
      for (const auto& X : dense::visibleSurfaceSamples(scene, cams, std::max(8, width / 13), 2)) {
        TiePoint p;
        p.position = X;
        p.triangulated = true;
        block.points.push_back(p);
      }
    const auto summary = dense::densify(block, Eigen::Vector3d::Zero(), dir + "/dense.ply", options);
    const PointCloud cloud = readCloud(dir + "/dense.ply");
    const int working = summary.images.front().width;
    const double gsd = syntheticGsd(flight) * width / working;
    const auto truth = dense::visibleSurfaceSamples(scene, cams, std::max(2, width / 80), 3);
    const auto acc = dense::measureDenseAccuracy(cloud, scene, truth, 2.0 * gsd);
    const bool ok = acc.median_distance <= 0.5 * gsd && acc.completeness >= 0.9;
    failures += ok ? 0 : 1;
    std::printf("%4u  %6d  %4dx%-4d %8zu  %10.3f  %7.3f  %13.3f  %7.1f  %s\n", seed, summary.images_used, working,
                summary.images.front().height, acc.points, acc.median_distance / gsd, acc.p90_distance / gsd,
                acc.completeness, summary.seconds_total, ok ? "hold" : "FAIL");
    if (a.count("report")) std::cout << summary.FullReport();
    std::fflush(stdout);
  }
  return failures == 0 ? 0 : 1;
}

int strechaMode(const std::map<std::string, std::string>& a) {
  const std::string set = get(a, "set", "");
  if (set.empty()) throw std::runtime_error("strecha: --set DIR is required");
  const int first = std::stoi(get(a, "first", "15"));
  const std::string out = get(a, "out", "/tmp/bench_densify_strecha");
  const volchange::strecha::StrechaSet strecha_set = volchange::strecha::readStrechaSet(set);
  std::vector<SyntheticCamera> cams;
  std::vector<std::string> names;
  for (const auto& camera : strecha_set.cameras) {
    if (static_cast<int>(cams.size()) == first) break;
    SyntheticCamera cam;
    cam.intrinsics = camera.intrinsics();
    cam.pose = camera.pose;
    cams.push_back(cam);
    names.push_back(camera.name);
  }
  fs::create_directories(out);
  writeColmapText(out + "/sparse", blockOf(cams, names), Eigen::Vector3d::Zero());
  dense::DensifyOptions options;
  options.max_image_size = std::stoi(get(a, "max-image-size", std::to_string(options.max_image_size)));
  options.threads = std::stoi(get(a, "threads", "0"));
  options.use_depth_cache = false;
  const auto summary = dense::densify(out + "/sparse", set + "/images", out + "/dense.ply", options);
  std::cout << summary.FullReport();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "rendered") return rendered(parseArgs(argc, argv, 2));
    if (mode == "strecha") return strechaMode(parseArgs(argc, argv, 2));
    std::cerr << "usage: bench_densify rendered|strecha [options] (see the source's header)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "bench_densify: " << e.what() << "\n";
    return 1;
  }
}
