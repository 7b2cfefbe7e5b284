#include <volchange/dense/densify.h>

#include "dense_view.h"
#include "depth_map.h"
#include "fusion.h"
#include "lru_cache.h"
#include "patch_match.h"
#include "view_selection.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/coordinate_shift.h>
#include <volchange/common/error.h>
#include <volchange/common/ply_io.h>
#include <volchange/registration/colmap_text.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace volchange::dense {
namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string number(double v, int precision = 17) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
  return buf;
}

// Everything a depth map depends on, as text, for its cache key.
std::string describeView(const DenseView& v) {
  std::ostringstream s;
  s << v.name << " " << v.file_size << " " << v.file_time << " " << v.width << "x" << v.height << " " << number(v.f) << " "
    << number(v.cx) << " " << number(v.cy);
  for (double p : v.original.params) s << " " << number(p);
  for (int k = 0; k < 9; ++k) s << " " << number(v.R(k / 3, k % 3));
  for (int k = 0; k < 3; ++k) s << " " << number(v.t[k]);
  return s.str();
}

std::string describePatchMatch(const DensifyOptions& o) {
  std::ostringstream s;
  s << "volchange depth map 2: " << o.max_image_size << " " << o.num_source_views << " " << o.best_k_views << " "
    << o.patch_match_iterations << " " << o.ncc_window_radius << " " << o.ncc_window_step << " "
    << o.ncc_max_window_scale << " " << number(o.ncc_max_self_similarity) << " " << number(o.ncc_sigma_color)
    << " " << number(o.ncc_sigma_spatial) << " " << number(o.max_photometric_cost) << " "
    << number(o.min_triangulation_angle_deg) << " " << o.seed;
  return s.str();
}

// A file name for the depth map of an image whose name may hold folders.
std::string depthFileName(const std::string& image_name) {
  std::string s = image_name;
  std::replace(s.begin(), s.end(), '/', '_');
  std::replace(s.begin(), s.end(), '\\', '_');
  return s + ".depth";
}

// Removes a temporary depth folder on the way out (success or not).
struct TemporaryFolder {
  std::string path;
  ~TemporaryFolder() {
    if (path.empty()) return;
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::vector<Eigen::Vector3d> readPoints3D(const std::string& path, const Eigen::Vector3d& shift) {
  std::vector<Eigen::Vector3d> points;
  std::ifstream in(path);
  if (!in) return points;  // a model of poses alone
  std::string line;
  int number_of_line = 0;
  while (std::getline(in, line)) {
    ++number_of_line;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    std::istringstream s(line);
    long id;
    double x, y, z;
    if (!(s >> id >> x >> y >> z))
      throw FileError(path, "line " + std::to_string(number_of_line), "expected POINT3D_ID X Y Z R G B ERROR TRACK[]");
    points.push_back(Eigen::Vector3d(x, y, z) - shift);
  }
  return points;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

bool DensifyOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (max_image_size < 0) return fail("max_image_size must be >= 0 (0: the original size), got " + std::to_string(max_image_size));
  if (max_image_size > 0 && max_image_size < 64) return fail("max_image_size must be at least 64 pixels, got " + std::to_string(max_image_size));
  if (num_source_views < 1 || num_source_views > 32) return fail("num_source_views must be in 1..32, got " + std::to_string(num_source_views));
  if (best_k_views < 1 || best_k_views > num_source_views)
    return fail("best_k_views must be in 1..num_source_views (" + std::to_string(num_source_views) + "), got " + std::to_string(best_k_views));
  if (patch_match_iterations < 1 || patch_match_iterations > 50)
    return fail("patch_match_iterations must be in 1..50, got " + std::to_string(patch_match_iterations));
  if (ncc_window_radius < 1 || ncc_window_radius > 15) return fail("ncc_window_radius must be in 1..15, got " + std::to_string(ncc_window_radius));
  if (ncc_window_step < 1 || ncc_window_step > ncc_window_radius)
    return fail("ncc_window_step must be in 1..ncc_window_radius, got " + std::to_string(ncc_window_step));
  if (ncc_max_window_scale < 1 || ncc_max_window_scale > 8 || (ncc_max_window_scale & (ncc_max_window_scale - 1)) != 0)
    return fail("ncc_max_window_scale must be 1, 2, 4 or 8, got " + std::to_string(ncc_max_window_scale));
  if (!(ncc_max_self_similarity > 0.0 && ncc_max_self_similarity <= 1.0))
    return fail("ncc_max_self_similarity must be in (0, 1], got " + number(ncc_max_self_similarity, 6));
  if (!(ncc_sigma_color > 0.0)) return fail("ncc_sigma_color must be > 0, got " + number(ncc_sigma_color, 6));
  if (!(ncc_sigma_spatial > 0.0)) return fail("ncc_sigma_spatial must be > 0, got " + number(ncc_sigma_spatial, 6));
  if (!(max_photometric_cost > 0.0 && max_photometric_cost <= 2.0))
    return fail("max_photometric_cost must be in (0, 2], got " + number(max_photometric_cost, 6));
  if (!(min_triangulation_angle_deg >= 0.0 && min_triangulation_angle_deg < 90.0))
    return fail("min_triangulation_angle_deg must be in [0, 90), got " + number(min_triangulation_angle_deg, 6));
  if (!(max_reprojection_error_px > 0.0)) return fail("max_reprojection_error_px must be > 0, got " + number(max_reprojection_error_px, 6));
  if (!(max_relative_depth_difference > 0.0 && max_relative_depth_difference < 1.0))
    return fail("max_relative_depth_difference must be in (0, 1), got " + number(max_relative_depth_difference, 6));
  if (min_views < 2 || min_views > num_source_views + 1)
    return fail("min_views must be in 2..num_source_views + 1 (" + std::to_string(num_source_views + 1) + "), got " +
                std::to_string(min_views));
  return true;
}

std::string DensifySummary::BriefReport() const {
  std::ostringstream s;
  s << "densify: " << images_used << " images used, " << images_skipped << " skipped; " << depth_maps_computed
    << " depth maps computed, " << depth_maps_from_cache << " from the cache; " << points << " points; median GSD "
    << number(median_gsd, 3) << "; " << number(seconds_total, 3) << " s";
  return s.str();
}

std::string DensifySummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  s << "time: preparation " << number(seconds_preparation, 3) << " s, depth maps " << number(seconds_depth, 3)
    << " s, fusion " << number(seconds_fusion, 3) << " s\n";
  s << "output: " << output_ply << " (shift " << number(shift.x(), 15) << ", " << number(shift.y(), 15) << ", "
    << number(shift.z(), 15) << ")\n";
  for (const auto& im : images) {
    s << "  " << im.name << ": ";
    if (!im.used) {
      s << "skipped: " << im.skip_reason << "\n";
      continue;
    }
    s << im.width << " x " << im.height << ", depth " << number(im.depth_min, 4) << " .. " << number(im.depth_max, 4)
      << ", " << im.depth_pixels << " depths, " << im.consistent_pixels << " fused, "
      << (im.from_cache ? std::string("from the cache") : number(im.seconds, 3) + " s") << ", sources:";
    for (const auto& n : im.source_views) s << " " << n;
    s << "\n";
  }
  return s.str();
}

DensifySummary densify(const registration::ImageBlock& block, const Eigen::Vector3d& shift, const std::string& output_ply,
                       const DensifyOptions& options, const ProgressCallback& progress) {
  const auto start = Clock::now();
  std::string error;
  if (!options.IsValid(&error)) throw Error("densify options: " + error);
  if (output_ply.empty()) throw Error("densify: no output file given");
  DensifySummary summary;
  summary.shift = shift;
  summary.output_ply = output_ply;

  // The views: every registered image, at the working size.
  std::vector<DenseView> views;
  std::vector<int> report_of_view;
  for (const auto& im : block.images) {
    DensifyImageReport report;
    report.name = im.name;
    if (!im.registered) {
      report.skip_reason = "not registered in the model";
      summary.images.push_back(report);
      continue;
    }
    views.push_back(DenseView::make(im.name, im.path, block.cameras[static_cast<std::size_t>(im.camera)].intrinsics.atOriginalSize(),
                                    im.pose, options.max_image_size));
    report.width = views.back().width;
    report.height = views.back().height;
    report_of_view.push_back(static_cast<int>(summary.images.size()));
    summary.images.push_back(report);
  }
  if (views.size() < 2) throw Error("densify: the model has " + std::to_string(views.size()) + " registered image(s); at least 2 are needed");
  std::vector<Eigen::Vector3d> points;
  for (const auto& p : block.points)
    if (p.triangulated) points.push_back(p.position);
  const auto neighbours = selectViews(views, points, options);

  // Where the depth maps go: the cache, or a temporary folder removed at the end.
  TemporaryFolder temporary;
  std::string depth_dir = options.depth_cache_dir;
  if (!options.use_depth_cache) {
    depth_dir = output_ply + ".depth-tmp";
    temporary.path = depth_dir;
  } else if (depth_dir.empty()) {
    depth_dir = (fs::absolute(output_ply).parent_path() / "depth").string();
  }
  std::error_code ec;
  fs::create_directories(depth_dir, ec);
  if (ec) throw FileError(depth_dir, "", "cannot create the depth map folder: " + ec.message());
  summary.seconds_preparation = secondsSince(start);

  // Depth maps, one image after the other, each on all threads.
  const auto depth_start = Clock::now();
  const std::size_t image_capacity = 2 * static_cast<std::size_t>(options.num_source_views + 1);
  LruCache<cv::Mat> greys(image_capacity, [&](int v) { return loadGrey(views[static_cast<std::size_t>(v)]); });
  std::vector<std::uint64_t> keys(views.size(), 0);
  std::vector<std::string> depth_paths(views.size());
  std::vector<bool> used(views.size(), false);
  std::vector<double> gsds;
  const std::string pm_text = describePatchMatch(options);
  for (std::size_t v = 0; v < views.size(); ++v) {
    DensifyImageReport& report = summary.images[static_cast<std::size_t>(report_of_view[v])];
    const ViewNeighbourhood& nb = neighbours[v];
    if (!nb.skip_reason.empty()) {
      report.skip_reason = nb.skip_reason;
      continue;
    }
    report.depth_min = nb.depth_min;
    report.depth_max = nb.depth_max;
    std::string key_text = pm_text + "\n" + describeView(views[v]) + "\nrange " + number(nb.depth_min) + " " + number(nb.depth_max);
    for (int s : nb.sources) {
      report.source_views.push_back(views[static_cast<std::size_t>(s)].name);
      key_text += "\n" + describeView(views[static_cast<std::size_t>(s)]);
    }
    keys[v] = cacheKey(key_text);
    depth_paths[v] = (fs::path(depth_dir) / depthFileName(views[v].name)).string();
    DepthMap map;
    if (options.use_depth_cache && readDepthMap(depth_paths[v], keys[v], &map)) {
      report.from_cache = true;
      ++summary.depth_maps_from_cache;
    } else {
      const auto t = Clock::now();
      const auto ref_grey = greys.get(static_cast<int>(v));
      std::vector<std::shared_ptr<const cv::Mat>> held;
      std::vector<PatchMatchSource> sources;
      for (int s : nb.sources) {
        held.push_back(greys.get(s));
        sources.push_back({&views[static_cast<std::size_t>(s)], held.back().get()});
      }
      map = patchMatch(views[v], *ref_grey, sources, nb.depth_min, nb.depth_max, options, [&](double f) {
        reportProgress(progress, "densify: depth maps", (static_cast<double>(v) + f) / static_cast<double>(views.size()));
      });
      writeDepthMap(depth_paths[v], map, keys[v]);
      report.seconds = secondsSince(t);
      ++summary.depth_maps_computed;
    }
    std::vector<double> depths;
    for (float d : map.depth)
      if (d > 0.0f) depths.push_back(d);
    report.depth_pixels = depths.size();
    if (depths.empty()) {
      report.skip_reason = "no pixel matched its source views";
      continue;
    }
    gsds.push_back(median(depths) / views[v].f);
    used[v] = true;
    reportProgress(progress, "densify: depth maps", static_cast<double>(v + 1) / static_cast<double>(views.size()));
  }
  summary.seconds_depth = secondsSince(depth_start);

  // Geometric check and fusion, then the cloud written at once.
  const auto fusion_start = Clock::now();
  LruCache<DepthMap> depth_maps(image_capacity, [&](int v) {
    DepthMap map;
    if (!readDepthMap(depth_paths[static_cast<std::size_t>(v)], keys[static_cast<std::size_t>(v)], &map))
      throw FileError(depth_paths[static_cast<std::size_t>(v)], "", "the depth map written by this run cannot be read back");
    return map;
  });
  FusionResult fused = fuseDepthMaps(views, neighbours, used, depth_maps, options, progress, "densify: fusion");
  for (std::size_t v = 0; v < views.size(); ++v) {
    DensifyImageReport& report = summary.images[static_cast<std::size_t>(report_of_view[v])];
    report.used = used[v];
    report.consistent_pixels = fused.consistent_pixels[v];
  }
  for (const auto& im : summary.images) (im.used ? summary.images_used : summary.images_skipped)++;
  summary.median_gsd = median(gsds);
  summary.points = fused.cloud.size();
  if (fused.cloud.empty())
    throw Error("densify: no point is seen consistently by " + std::to_string(options.min_views) +
                " views (" + std::to_string(summary.images_used) + " images matched); nothing written");
  fused.cloud.shift = shift;
  fused.cloud.source.double_coordinates = true;  // survey coordinates: x y z in double in the PLY
  writeFileAtomically(output_ply, [&](std::ostream& out) { writePly(out, fused.cloud, WriteOptions()); });
  summary.seconds_fusion = secondsSince(fusion_start);
  summary.seconds_total = secondsSince(start);
  return summary;
}

DensifySummary densify(const std::string& sparse_dir, const std::string& images_dir, const std::string& output_ply,
                       const DensifyOptions& options, const ProgressCallback& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("densify options: " + error);
  if (!fs::is_directory(sparse_dir)) throw FileError(sparse_dir, "", "is not a folder (expected a COLMAP text model)");
  if (!fs::is_directory(images_dir)) throw FileError(images_dir, "", "is not a folder (expected the model's images)");
  // Read once in the file's frame to choose the shift from the first camera, then in the shifted frame.
  registration::ImageBlock block = registration::readColmapText(sparse_dir, images_dir, Eigen::Vector3d::Zero());
  const Eigen::Vector3d shift = ShiftPolicy::automatic().shiftFor(block.images.front().pose.centre());
  if (!shift.isZero()) block = registration::readColmapText(sparse_dir, images_dir, shift);
  for (const auto& X : readPoints3D((fs::path(sparse_dir) / "points3D.txt").string(), shift)) {
    registration::TiePoint p;
    p.position = X;
    p.triangulated = true;
    block.points.push_back(p);
  }
  return densify(block, shift, output_ply, options, progress);
}

}  // namespace volchange::dense
