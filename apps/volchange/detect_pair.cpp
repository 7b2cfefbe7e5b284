#include "detect_pair.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/progress.h>
#include <volchange/filters/changed_voxel_cloud.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <future>
#include <ostream>

namespace volchange::cli {

void addDetectOptions(po::options_description& options) {
  const HierarchicalOctreeComparator::Options o;
  const VolumeFromChangedVoxels::Options vo;
  options.add_options()
      ("depth", po::value<int>()->default_value(o.depth),
       "finest octree depth (root = bounding cube = 0); 0 = automatic from the point density")
      ("coarse-depth", po::value<int>()->default_value(o.coarse_depth),
       "depth at which every occupied node is scored; 0 = automatic: two depths above the finest, one where its sub-voxels would be wider than 1.5 m")
      ("leaf-size", po::value<double>()->default_value(o.leaf_size),
       "finest voxel edge in m (overrides --depth); 0 = from the depth")
      ("subvoxels", po::value<int>()->default_value(o.subvoxels), "sub-voxels per node: 1, 8 or 64")
      ("threshold", po::value<double>()->default_value(o.threshold),
       "score threshold at the finest depth, 1/m^6; 0 = automatic (Poisson model of the counts)")
      ("min-component", po::value<int>()->default_value(o.min_component),
       "smallest connected change kept, in finest voxels")
      ("min-component-extent", po::value<double>()->default_value(o.min_component_extent),
       "smallest span of a connected change kept, m (along its widest axis); 0 = no extent test")
      ("surface-distance", po::value<double>()->default_value(o.surface_distance),
       "distance under which a point has a counterpart in the other date, m; 0 = automatic")
      ("plane-distance", po::value<double>()->default_value(o.plane_distance),
       "distance from the other date's local plane beyond which a point is changed, m; 0 = automatic (the "
       "dates' noise and registration residual)")
      ("max-hole-size", po::value<double>()->default_value(o.max_hole_size),
       "widest hole in one date's surface, m, bridged where the other date saw it; 0 = none bridged")
      ("grid-size", po::value<double>()->default_value(vo.grid_size),
       "ground cell of the volume raster, m; 0 = chosen from the voxel size and the point density")
      ("registration-residual", po::value<double>()->default_value(vo.registration_residual),
       "misregistration between the dates, m (RMS displacement of a point): widens the volumes' 95% "
       "intervals; 0 = the residual the detector measures alone")
      ("threads,j", po::value<int>()->default_value(o.threads),
       "worker threads, 0 = all cores (same results whatever the number)")
      ("format", po::value<std::string>()->default_value("ply"),
       "ply, las or laz: the format of the per-point cloud outputs");
}

std::string cloudOutputExtension(const po::variables_map& vm) {
  const std::string f = vm["format"].as<std::string>();
  if (f != "ply" && f != "las" && f != "laz") throw po::error("--format must be ply, las or laz, not '" + f + "'");
  return f;
}

PairChangeOptions detectOptionsFrom(const po::variables_map& vm) {
  PairChangeOptions o;
  o.detection.depth = vm["depth"].as<int>();
  o.detection.coarse_depth = vm["coarse-depth"].as<int>();
  o.detection.leaf_size = vm["leaf-size"].as<double>();
  o.detection.subvoxels = vm["subvoxels"].as<int>();
  o.detection.threshold = vm["threshold"].as<double>();
  o.detection.min_component = vm["min-component"].as<int>();
  o.detection.min_component_extent = vm["min-component-extent"].as<double>();
  o.detection.surface_distance = vm["surface-distance"].as<double>();
  o.detection.plane_distance = vm["plane-distance"].as<double>();
  o.detection.max_hole_size = vm["max-hole-size"].as<double>();
  o.detection.threads = vm["threads"].as<int>();
  o.volume.threads = o.detection.threads;
  o.volume.grid_size = vm["grid-size"].as<double>();
  o.volume.registration_residual = vm["registration-residual"].as<double>();
  std::string why;
  if (!o.IsValid(&why)) throw po::error(why);
  const ProgressCallback progress = terminalProgress(showProgress(vm));
  o.detection.progress = progress;
  o.volume.progress = progress;
  return o;
}

namespace {

/// The cloud as read, plus the two change fields; CloudCompare loads a PLY property as a scalar field
/// only when its name contains "scal", hence the prefix.
PointCloud withChangeFields(const PointCloud& cloud, const std::vector<std::uint8_t>& changed,
                            const std::vector<float>& scores) {
  PointCloud out = cloud;
  ScalarField& c = out.addField("scalar_changed", FieldType::UInt8);
  for (std::size_t i = 0; i < changed.size(); ++i) c.values[i] = changed[i];
  ScalarField& s = out.addField("scalar_change_score", FieldType::Float32);
  for (std::size_t i = 0; i < scores.size(); ++i) s.values[i] = scores[i];
  return out;
}

nlohmann::json changesJson(const PairChange& r, const PairChangeOptions& options, const Eigen::Vector3d& shift) {
  const auto& d = r.detection;
  const auto& v = r.volume;
  nlohmann::json j;
  j["reference_points"] = d.reference_points;
  j["target_points"] = d.target_points;
  j["reference_changed"] = d.reference_changed;
  j["target_changed"] = d.target_changed;
  j["removed_m3"] = v.removed_m3;
  j["added_m3"] = v.added_m3;
  // The 95% intervals (volume_from_changed_voxels.h states the model) and the parts they come from.
  j["removed_m3_ci95"] = {v.removed_interval.lo95(), v.removed_interval.hi95()};
  j["added_m3_ci95"] = {v.added_interval.lo95(), v.added_interval.hi95()};
  j["removed_m3_sigma"] = v.removed_interval.sigma_m3();
  j["added_m3_sigma"] = v.added_interval.sigma_m3();
  const auto parts = [](const VolumeInterval& i) {
    return nlohmann::json{{"random_sigma_m3", i.random_sigma_m3},
                          {"systematic_sigma_m3", i.systematic_sigma_m3},
                          {"edge_sigma_m3", i.edge_sigma_m3},
                          {"two_surface_below_m3", i.two_surface_below_m3},
                          {"two_surface_above_m3", i.two_surface_above_m3},
                          {"unseen_below_m3", i.unseen_below_m3},
                          {"unseen_above_m3", i.unseen_above_m3},
                          {"undetected_m3", i.undetected_m3},
                          {"above_detection_m3", i.above_detection_m3}};
  };
  j["volume_uncertainty"] = {{"removed", parts(v.removed_interval)},
                             {"added", parts(v.added_interval)},
                             {"registration_sigma_m", v.registration_sigma_m},
                             {"registration_residual_m", options.volume.registration_residual},
                             {"reference_noise_m", v.reference_noise_m},
                             {"target_noise_m", v.target_noise_m},
                             {"median_level_of_detection_m", v.median_level_of_detection_m},
                             {"cells_below_detection", v.cells_below_detection}};
  j["grid_size_m"] = v.grid_size;
  j["volume_cells"] = v.cells.size();
  j["volume_cells_filled"] = v.cells_filled;
  j["volume_cells_left_out"] = v.cells_left_out;
  j["leaf_size_m"] = d.leaf_size;
  j["depth"] = d.depth;
  j["coarse_depth"] = d.coarse_depth;
  j["subvoxels"] = d.subvoxels;
  j["threshold"] = d.depths.empty() ? 0.0 : d.depths.back().threshold;
  j["threshold_automatic"] = options.detection.threshold == 0.0;
  j["density_ratio"] = d.density_ratio;
  j["surface_distance_m"] = d.surface_distance;
  j["plane_distance_m"] = d.plane_distance;
  j["max_hole_size_m"] = options.detection.max_hole_size;
  j["warnings"] = d.warnings;
  j["volume_warnings"] = v.warnings;
  j["changed_voxels"] = d.finest_changed_voxels;
  j["components_kept"] = d.components_kept;
  j["components_dropped"] = d.components_dropped;
  j["points_without_free_space_evidence"] = d.points_without_free_space_evidence;
  j["shift"] = {shift.x(), shift.y(), shift.z()};
  nlohmann::json depths = nlohmann::json::array();
  for (const auto& level : d.depths)
    depths.push_back({{"depth", level.depth},
                      {"leaf_size_m", level.leaf_size},
                      {"threshold", level.threshold},
                      {"nodes_occupied", level.nodes_occupied},
                      {"nodes_examined", level.nodes_examined},
                      {"nodes_changed", level.nodes_changed},
                      {"seconds", level.seconds}});
  j["depths"] = depths;
  j["detection_seconds"] = d.seconds;
  j["volume_seconds"] = v.seconds;
  return j;
}

}  // namespace

PairChange detectPair(const PointCloud& reference, const PointCloud& target, const PairChangeOptions& options,
                      const std::string& outdir, const std::string& reference_path, const std::string& target_path,
                      std::chrono::steady_clock::time_point started, const std::string& cloud_extension) {
  namespace fs = std::filesystem;
  const auto file = [&](const char* name) { return (fs::path(outdir) / name).string(); };
  const auto cloudFile = [&](const char* stem) { return file(stem) + "." + cloud_extension; };
  if (!outdir.empty()) {
    std::error_code ec;
    fs::create_directories(outdir, ec);
    if (ec) throw FileError(outdir, "", "cannot create the folder: " + ec.message());
  }
  // The per-point outputs need only the detector's result: they are written while the volumes are computed,
  // the two clouds on two threads (all in turn with --threads 1). Each task owns copies of the flags and
  // scores: comparePair's result moves when it returns.
  std::vector<std::future<void>> written;
  const auto writePointOutputs = [&](const PairChange& d) {
    if (outdir.empty()) return;
    const auto launch = options.detection.threads == 1 ? std::launch::deferred : std::launch::async;
    written.push_back(std::async(launch, [&, changed = d.reference_changed, scores = d.reference_scores] {
      writeCloud(cloudFile("reference"), withChangeFields(reference, changed, scores));
    }));
    written.push_back(std::async(launch, [&, changed = d.target_changed, scores = d.target_scores, voxels = d.voxels] {
      writeCloud(cloudFile("target"), withChangeFields(target, changed, scores));
      writeCloud(cloudFile("changed_voxels"), changedVoxelsToCloud(voxels, reference.shift, "scalar_"));
    }));
  };
  PairChange r = comparePair(reference, target, options, writePointOutputs);
  for (auto& w : written) w.get();  // runs the deferred ones; rethrows a write's FileError
  // Doubtful automatic choices are printed whatever --quiet says: they are about the result, not progress.
  for (const std::string& w : r.detection.warnings) std::cerr << "volchange: warning: " << w << "\n";
  for (const std::string& w : r.volume.warnings) std::cerr << "volchange: warning: " << w << "\n";
  if (outdir.empty()) return r;

  // No change, no raster (a GeoTIFF needs at least one cell); one left by an earlier run into this folder
  // would describe another result.
  if (!r.volume.cells.empty()) {
    writeHeightChangeGeoTiff(file("height_change.tif"), r.volume, reference.shift);
  } else {
    std::error_code ec;
    fs::remove(file("height_change.tif"), ec);
    if (ec) throw FileError(file("height_change.tif"), "", "cannot remove the raster of an earlier run: " + ec.message());
  }
  writeHeightChangeCsv(file("height_change.csv"), r.volume, reference.shift);
  writeFileAtomically(file("report.txt"),
                      [&](std::ostream& out) { out << r.detection.FullReport() << "\n" << r.volume.FullReport(); });
  nlohmann::json j = changesJson(r, options, reference.shift);
  if (!reference_path.empty()) j["reference"] = reference_path;
  if (!target_path.empty()) j["target"] = target_path;
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  writeFileAtomically(file("changes.json"), [&](std::ostream& out) { out << j.dump(2) << "\n"; });
  return r;
}

}  // namespace volchange::cli
