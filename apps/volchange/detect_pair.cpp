#include "detect_pair.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <ostream>

namespace volchange::cli {

void addDetectOptions(po::options_description& options) {
  options.add_options()
      ("depth", po::value<int>()->default_value(0), "finest octree depth; 0 = chosen from the point density")
      ("coarse-depth", po::value<int>()->default_value(7), "depth at which every occupied node is scored")
      ("leaf-size", po::value<double>()->default_value(0.0), "finest voxel edge, m (overrides --depth); 0 = automatic")
      ("subvoxels", po::value<int>()->default_value(8), "sub-voxels per density vector: 1, 8 or 64")
      ("threshold", po::value<double>()->default_value(0.0), "change threshold on the score, 1/m^6; 0 = automatic")
      ("min-component", po::value<int>()->default_value(3), "drop changed components of fewer finest voxels")
      ("surface-distance", po::value<double>()->default_value(0.0), "distance under which a point has a "
       "counterpart in the other date, m; 0 = automatic")
      ("grid-size", po::value<double>()->default_value(0.0), "volume ground cell, m; 0 = a multiple of the leaf "
       "size holding enough points of each date")
      ("threads,j", po::value<int>()->default_value(0), "worker threads, 0 = all cores (same results whatever the number)");
}

DetectOptions detectOptionsFrom(const po::variables_map& vm) {
  DetectOptions o;
  o.comparator.depth = vm["depth"].as<int>();
  o.comparator.coarse_depth = vm["coarse-depth"].as<int>();
  o.comparator.leaf_size = vm["leaf-size"].as<double>();
  o.comparator.subvoxels = vm["subvoxels"].as<int>();
  o.comparator.threshold = vm["threshold"].as<double>();
  o.comparator.min_component = vm["min-component"].as<int>();
  o.comparator.surface_distance = vm["surface-distance"].as<double>();
  o.comparator.threads = vm["threads"].as<int>();
  o.volume.grid_size = vm["grid-size"].as<double>();
  std::string why;
  if (!o.comparator.IsValid(&why)) throw po::error(why);
  if (!o.volume.IsValid(&why)) throw po::error(why);
  const ProgressCallback progress = terminalProgress(showProgress(vm));
  o.comparator.progress = progress;
  o.volume.progress = progress;
  return o;
}

namespace {

PointCloud changedPoints(const PointCloud& cloud, const std::vector<std::uint8_t>& changed) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < changed.size(); ++i)
    if (changed[i]) keep.push_back(i);
  return cloud.subset(keep);
}

nlohmann::json summaryJson(const DetectResult& r) {
  const auto& d = r.detection;
  const auto& v = r.volume;
  return {{"detection",
           {{"reference_points", d.reference_points}, {"target_points", d.target_points},
            {"reference_changed", d.reference_changed}, {"target_changed", d.target_changed},
            {"depth", d.depth}, {"leaf_size", d.leaf_size}, {"finest_changed_voxels", d.finest_changed_voxels},
            {"surface_distance", d.surface_distance}, {"seconds", d.seconds}}},
          {"volume",
           {{"removed_m3", v.removed_m3}, {"added_m3", v.added_m3}, {"grid_size", v.grid_size},
            {"cells", v.cells.size()}, {"cells_filled", v.cells_filled}, {"cells_left_out", v.cells_left_out},
            {"seconds", v.seconds}}}};
}

void writePairOutputs(const PointCloud& reference, const PointCloud& target, const DetectResult& r,
                      const std::string& outdir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(outdir, ec);
  if (ec) throw FileError(outdir, "", "cannot create the folder: " + ec.message());
  const fs::path dir(outdir);
  writeCloud((dir / "removed.ply").string(), changedPoints(reference, r.reference_changed));
  writeCloud((dir / "added.ply").string(), changedPoints(target, r.target_changed));
  writeFileAtomically((dir / "changed_voxels.csv").string(), [&](std::ostream& out) {
    out << "x,y,z,size,score,depth,sign\n";
    char line[256];
    for (const auto& v : r.voxels) {
      const Eigen::Vector3d g = v.center + reference.shift;
      std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.4f,%.6g,%d,%d\n", g.x(), g.y(), g.z(), v.size, v.score,
                    static_cast<int>(v.depth), static_cast<int>(v.sign));
      out << line;
    }
  });
  if (!r.volume.cells.empty()) writeHeightChangeGeoTiff((dir / "height_change.tif").string(), r.volume, reference.shift);
  writeHeightChangeCsv((dir / "height_change.csv").string(), r.volume, reference.shift);
  writeFileAtomically((dir / "summary.json").string(), [&](std::ostream& out) { out << summaryJson(r).dump(2) << "\n"; });
  writeFileAtomically((dir / "report.txt").string(),
                      [&](std::ostream& out) { out << r.detection.FullReport() << "\n" << r.volume.FullReport(); });
}

}  // namespace

DetectResult detectPair(const PointCloud& reference, const PointCloud& target, const DetectOptions& options,
                        const std::string& outdir) {
  DetectResult r;
  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options.comparator);
  comparator.setReferenceCloud(reference);
  comparator.setTargetCloud(target);
  r.detection = comparator.compute();
  r.voxels = comparator.finestChangedVoxels();
  r.reference_changed = comparator.referenceChanged();
  r.target_changed = comparator.targetChanged();

  VolumeFromChangedVoxels volume;
  volume.setOptions(options.volume);
  volume.setReferenceCloud(reference);
  volume.setTargetCloud(target);
  volume.setChangedVoxels(r.voxels);
  r.volume = volume.compute();
  if (!outdir.empty()) writePairOutputs(reference, target, r, outdir);
  return r;
}

}  // namespace volchange::cli
