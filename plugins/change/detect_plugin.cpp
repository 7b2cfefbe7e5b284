// The volchange plugin "detect": hierarchical volumetric change between two dates, and its volumes.
#include <volchange/filters/changed_voxel_cloud.h>

#include <volchange/filters/pair_change.h>

#include <volchange/plugins/plugin_sdk.h>

namespace volchange::plugins {

namespace {

PointCloud withChangeFields(PointCloud cloud, const std::vector<std::uint8_t>& changed, const std::vector<float>& scores) {
  ScalarField& c = cloud.addField("changed", FieldType::UInt8);
  ScalarField& s = cloud.addField("change_score", FieldType::Float32);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    c.values[i] = changed[i];
    s.values[i] = scores[i];
  }
  return cloud;
}

vc_status runDetect(const vc_run_args* args, vc_result* result) {
  return sdk::runAction(args, result, [](const sdk::ActionContext& in, sdk::ActionResult& out) {
    const PointCloud& reference = in.input(0);
    PointCloud target = in.input(1);
    target.setShift(reference.shift);
    PairChangeOptions o;
    o.detection.depth = static_cast<int>(in.integer("depth"));
    o.detection.coarse_depth = static_cast<int>(in.integer("coarse_depth"));
    o.detection.leaf_size = in.number("leaf_size");
    o.detection.subvoxels = static_cast<int>(in.integer("subvoxels"));
    o.detection.threshold = in.number("threshold");
    o.detection.min_component = static_cast<int>(in.integer("min_component"));
    o.detection.surface_distance = in.number("surface_distance");
    o.detection.plane_distance = in.number("plane_distance");
    o.detection.max_hole_size = in.number("max_hole_size");
    o.detection.threads = static_cast<int>(in.integer("threads"));
    o.volume.grid_size = in.number("grid_size");
    o.detection.progress = o.volume.progress = in.progress();
    const PairChange r = comparePair(reference, target, o);

    out.addCloud("reference", withChangeFields(reference, r.reference_changed, r.reference_scores));
    out.addCloud("target", withChangeFields(target, r.target_changed, r.target_scores));
    out.addCloud("changed_voxels", changedVoxelsToCloud(r.voxels, reference.shift));
    out.addValue("removed_m3", r.volume.removed_m3);
    out.addValue("added_m3", r.volume.added_m3);
    out.addValue("grid_size", r.volume.grid_size);
    out.addValue("leaf_size", r.detection.leaf_size);
    out.addValue("depth", r.detection.depth);
    out.addValue("reference_changed", static_cast<double>(r.detection.reference_changed));
    out.addValue("target_changed", static_cast<double>(r.detection.target_changed));
    out.addValue("changed_voxels", static_cast<double>(r.voxels.size()));
    out.setReport(r.detection.FullReport() + "\n" + r.volume.FullReport());
  });
}

// Defaults are the library's, so the plugin and `volchange detect` start from the same place.
const HierarchicalOctreeComparator::Options kDetection;
const VolumeFromChangedVoxels::Options kVolume;
const std::string kDepth = std::to_string(kDetection.depth), kCoarse = std::to_string(kDetection.coarse_depth),
                  kLeaf = std::to_string(kDetection.leaf_size), kSub = std::to_string(kDetection.subvoxels),
                  kThreshold = std::to_string(kDetection.threshold), kMin = std::to_string(kDetection.min_component),
                  kSurface = std::to_string(kDetection.surface_distance),
                  kPlane = std::to_string(kDetection.plane_distance), kHole = std::to_string(kDetection.max_hole_size),
                  kGrid = std::to_string(kVolume.grid_size),
                  kThreads = std::to_string(kDetection.threads);

const vc_param_desc kParams[] = {
    {"depth", VC_PARAM_INT, kDepth.c_str(), 0, 15, "finest octree depth; 0 = chosen from the point density"},
    {"coarse_depth", VC_PARAM_INT, kCoarse.c_str(), 0, 15, "depth at which every occupied node is scored; 0 = two above the finest, one where its sub-voxels would be wider than 1.5 m"},
    {"leaf_size", VC_PARAM_DOUBLE, kLeaf.c_str(), 0, 1e4, "finest voxel edge, m (overrides depth); 0 = from the depth"},
    {"subvoxels", VC_PARAM_INT, kSub.c_str(), 1, 64, "sub-voxels per density vector: 1, 8 or 64"},
    {"threshold", VC_PARAM_DOUBLE, kThreshold.c_str(), 0, 1e300, "change threshold on the score, 1/m^6; 0 = automatic"},
    {"min_component", VC_PARAM_INT, kMin.c_str(), 1, 1e9, "drop connected changes of fewer finest voxels"},
    {"surface_distance", VC_PARAM_DOUBLE, kSurface.c_str(), 0, 1e4, "distance under which a point has a counterpart, m; 0 = automatic"},
    {"plane_distance", VC_PARAM_DOUBLE, kPlane.c_str(), 0, 1e4,
     "distance from the other date's local plane beyond which a point is changed, m; 0 = automatic"},
    {"max_hole_size", VC_PARAM_DOUBLE, kHole.c_str(), 0, 1e4,
     "widest hole in one date's surface bridged where the other date saw it, m; 0 = none"},
    {"grid_size", VC_PARAM_DOUBLE, kGrid.c_str(), 0, 1e4, "volume ground cell, m; 0 = from the voxels"},
    {"threads", VC_PARAM_INT, kThreads.c_str(), 0, 4096, "worker threads, 0 = all cores (same result whatever the number)"},
};
const char* const kChangeFields[] = {"changed", "change_score"};
const char* const kVoxelFields[] = {"size", "score", "depth", "sign"};
const vc_port_desc kInputs[] = {
    {"reference", "the earlier date", nullptr, 0},
    {"target", "the later date (re-expressed in the reference's shift)", nullptr, 0},
};
const vc_port_desc kOutputs[] = {
    {"reference", "the reference with changed (0/1) and change_score per point", kChangeFields, 2},
    {"target", "the target with changed (0/1) and change_score per point", kChangeFields, 2},
    {"changed_voxels", "centres of the finest changed voxels (sign -1 removed, +1 added)", kVoxelFields, 4},
};
const vc_action kActions[] = {
    {"detect", "what changed between two dates, and the volumes removed and added (as volchange detect)", kParams,
     sizeof kParams / sizeof kParams[0], kInputs, 2, kOutputs, 3, runDetect},
};
const vc_plugin kPlugin = {VOLCHANGE_PLUGIN_ABI_VERSION, "detect",
                           "hierarchical volumetric change detection on an octree (HierarchicalOctreeComparator)",
                           VOLCHANGE_VERSION, kActions, 1, sdk::releaseResult};

}  // namespace

}  // namespace volchange::plugins

extern "C" VC_EXPORT const vc_plugin* volchange_plugin_v1(void) { return &volchange::plugins::kPlugin; }
