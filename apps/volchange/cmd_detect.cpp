// volchange detect REFERENCE TARGET -o OUTDIR: hierarchical volumetric change between two dates.

#include "command_line.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/progress.h>
#include <volchange/filters/hierarchical_octree_comparator.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <iostream>

namespace volchange::cli {

namespace {

/// Every input point in input order with its fields, plus the two change fields CloudCompare shows.
void addChangeFields(PointCloud& cloud, const std::vector<std::uint8_t>& changed, const std::vector<float>& scores) {
  ScalarField& c = cloud.addField("scalar_changed", FieldType::UInt8);
  for (std::size_t i = 0; i < changed.size(); ++i) c.values[i] = changed[i];
  ScalarField& s = cloud.addField("scalar_change_score", FieldType::Float32);
  for (std::size_t i = 0; i < scores.size(); ++i) s.values[i] = scores[i];
}

PointCloud voxelCloud(const ChangedVoxels& voxels, const Eigen::Vector3d& shift) {
  PointCloud cloud;
  cloud.shift = shift;
  cloud.points.reserve(voxels.size());
  for (const ChangedVoxel& v : voxels) cloud.points.push_back(v.center.cast<float>());
  ScalarField& size = cloud.addField("scalar_size", FieldType::Float32);
  ScalarField& score = cloud.addField("scalar_score", FieldType::Float32);
  ScalarField& depth = cloud.addField("scalar_depth", FieldType::UInt8);
  ScalarField& sign = cloud.addField("scalar_sign", FieldType::Int8);
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    size.values[i] = voxels[i].size;
    score.values[i] = voxels[i].score;
    depth.values[i] = voxels[i].depth;
    sign.values[i] = voxels[i].sign;
  }
  return cloud;
}

int runDetect(const std::vector<std::string>& args) {
  return guarded("detect", [&] {
    const auto t0 = std::chrono::steady_clock::now();
    HierarchicalOctreeComparator::Options o;
    VolumeFromChangedVoxels::Options vo;
    std::string out_dir;
    po::options_description options("options");
    options.add_options()
      ("output,o", po::value<std::string>(&out_dir)->required(), "output folder (created)")
      ("depth", po::value<int>(&o.depth)->default_value(o.depth),
       "finest octree depth (root = bounding cube = 0); 0 = automatic from the point density")
      ("coarse-depth", po::value<int>(&o.coarse_depth)->default_value(o.coarse_depth),
       "depth at which every occupied node is scored")
      ("leaf-size", po::value<double>(&o.leaf_size)->default_value(o.leaf_size),
       "finest voxel edge in m (overrides --depth; 0 = from the depth)")
      ("subvoxels", po::value<int>(&o.subvoxels)->default_value(o.subvoxels), "sub-voxels per node: 1, 8 or 64")
      ("threshold", po::value<double>(&o.threshold)->default_value(o.threshold),
       "score threshold at the finest depth, 1/m^6; 0 = automatic (Poisson model of the counts)")
      ("min-component", po::value<int>(&o.min_component)->default_value(o.min_component),
       "smallest connected change kept, in finest voxels")
      ("grid-size", po::value<double>(&vo.grid_size)->default_value(vo.grid_size),
       "ground cell size of the volume raster in m; 0 = from the voxel size")
      ("threads,j", po::value<int>(&o.threads)->default_value(o.threads), "worker threads, 0 = all cores");
    po::variables_map vm;
    if (!parse("detect",
               "Finds what changed between two survey dates (hierarchical density comparison on an octree) and\n"
               "how many cubic metres were removed and added. Writes OUTDIR/reference.ply and target.ply (every\n"
               "point with scalar_changed and scalar_change_score), changed_voxels.ply, changes.json and the\n"
               "height-change raster height_change.tif / .csv.",
               options, {{"REFERENCE", 1}, {"TARGET", 1}}, args, vm))
      return 0;
    const bool progress = showProgress(vm);
    o.progress = terminalProgress(progress);
    vo.progress = o.progress;
    std::string why;
    if (!o.IsValid(&why)) throw Error(why);
    if (!vo.IsValid(&why)) throw Error(why);

    const std::string reference_path = vm["REFERENCE"].as<std::string>();
    const std::string target_path = vm["TARGET"].as<std::string>();
    ReadOptions read;
    PointCloud reference = readCloud(reference_path, read);
    read.shift = ShiftPolicy::fixed(reference.shift);
    PointCloud target = readCloud(target_path, read);
    if (reference.empty()) throw FileError(reference_path, "", "the cloud holds no point");
    if (target.empty()) throw FileError(target_path, "", "the cloud holds no point");
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw FileError(out_dir, "", "cannot create the output folder: " + ec.message());

    HierarchicalOctreeComparator comparator;
    comparator.setOptions(o);
    comparator.setReferenceCloud(reference);
    comparator.setTargetCloud(target);
    const HierarchicalOctreeComparator::Summary summary = comparator.compute();

    VolumeFromChangedVoxels volume;
    volume.setOptions(vo);
    volume.setReferenceCloud(reference);
    volume.setTargetCloud(target);
    volume.setChangedVoxels(comparator.finestChangedVoxels());
    const VolumeFromChangedVoxels::Summary volumes = volume.compute();

    const auto file = [&](const char* name) { return (std::filesystem::path(out_dir) / name).string(); };
    writeHeightChangeGeoTiff(file("height_change.tif"), volumes, reference.shift);
    writeHeightChangeCsv(file("height_change.csv"), volumes, reference.shift);
    writeCloud(file("changed_voxels.ply"), voxelCloud(comparator.finestChangedVoxels(), reference.shift));
    addChangeFields(reference, comparator.referenceChanged(), comparator.referenceScores());
    addChangeFields(target, comparator.targetChanged(), comparator.targetScores());
    writeCloud(file("reference.ply"), reference);
    writeCloud(file("target.ply"), target);

    nlohmann::json j;
    j["reference"] = reference_path;
    j["target"] = target_path;
    j["reference_points"] = summary.reference_points;
    j["target_points"] = summary.target_points;
    j["reference_changed"] = summary.reference_changed;
    j["target_changed"] = summary.target_changed;
    j["removed_m3"] = volumes.removed_m3;
    j["added_m3"] = volumes.added_m3;
    j["grid_size_m"] = volumes.grid_size;
    j["leaf_size_m"] = summary.leaf_size;
    j["depth"] = summary.depth;
    j["coarse_depth"] = summary.coarse_depth;
    j["subvoxels"] = summary.subvoxels;
    j["threshold"] = summary.depths.empty() ? 0.0 : summary.depths.back().threshold;
    j["threshold_automatic"] = o.threshold == 0.0;
    j["density_ratio"] = summary.density_ratio;
    j["surface_distance_m"] = summary.surface_distance;
    j["changed_voxels"] = summary.finest_changed_voxels;
    j["components_kept"] = summary.components_kept;
    j["components_dropped"] = summary.components_dropped;
    j["points_without_free_space_evidence"] = summary.points_without_free_space_evidence;
    j["shift"] = {reference.shift.x(), reference.shift.y(), reference.shift.z()};
    nlohmann::json depths = nlohmann::json::array();
    for (const auto& d : summary.depths)
      depths.push_back({{"depth", d.depth},
                        {"leaf_size_m", d.leaf_size},
                        {"threshold", d.threshold},
                        {"nodes_occupied", d.nodes_occupied},
                        {"nodes_examined", d.nodes_examined},
                        {"nodes_changed", d.nodes_changed},
                        {"seconds", d.seconds}});
    j["depths"] = depths;
    j["detection_seconds"] = summary.seconds;
    j["volume_seconds"] = volumes.seconds;
    j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    writeFileAtomically(file("changes.json"), [&](std::ostream& out) { out << j.dump(2) << "\n"; });

    std::cout << summary.BriefReport() << "\n" << volumes.BriefReport() << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("detect", "find what changed between two dates, and the volumes removed and added", runDetect);

}  // namespace volchange::cli
