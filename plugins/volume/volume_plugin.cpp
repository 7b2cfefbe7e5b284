// The volchange plugin "volume": removed and added volumes from changed voxels (VolumeFromChangedVoxels).
#include <volchange/filters/changed_voxel_cloud.h>

#include <volchange/filters/volume_from_changed_voxels.h>
#include <volchange/plugins/plugin_sdk.h>

namespace volchange::plugins {

namespace {

// One point per ground cell at its centre and the reference height, with the heights as fields.
PointCloud cellCloud(const VolumeFromChangedVoxels::Summary& s, const Eigen::Vector3d& shift) {
  PointCloud cloud;
  cloud.shift = shift;
  for (const auto& c : s.cells) {
    const Eigen::Vector2d xy = s.origin + s.grid_size * Eigen::Vector2d(c.ix + 0.5, c.iy + 0.5);
    cloud.points.emplace_back(static_cast<float>(xy.x()), static_cast<float>(xy.y()), static_cast<float>(c.reference_height));
  }
  const char* names[] = {"reference_height", "target_height", "height_change"};
  for (int k = 0; k < 3; ++k) {
    ScalarField& f = cloud.addField(names[k], FieldType::Float64);
    for (std::size_t i = 0; i < s.cells.size(); ++i)
      f.values[i] = k == 0 ? s.cells[i].reference_height : k == 1 ? s.cells[i].target_height : s.cells[i].height_change;
  }
  return cloud;
}

vc_status runVolume(const vc_run_args* args, vc_result* result) {
  return sdk::runAction(args, result, [](const sdk::ActionContext& in, sdk::ActionResult& out) {
    const PointCloud& reference = in.input(0);
    PointCloud target = in.input(1);
    target.setShift(reference.shift);
    const ChangedVoxels voxels = changedVoxelsFromCloud(in.input(2), reference.shift);
    VolumeFromChangedVoxels::Options o;
    o.grid_size = in.number("grid_size");
    o.min_points_per_cell = static_cast<int>(in.integer("min_points_per_cell"));
    o.hole_fill_distance = in.number("hole_fill_distance");
    o.progress = in.progress();
    VolumeFromChangedVoxels volume;
    volume.setOptions(o);
    volume.setReferenceCloud(reference);
    volume.setTargetCloud(target);
    volume.setChangedVoxels(voxels);
    const VolumeFromChangedVoxels::Summary s = volume.compute();
    out.addCloud("cells", cellCloud(s, reference.shift));
    out.addValue("removed_m3", s.removed_m3);
    out.addValue("added_m3", s.added_m3);
    out.addValue("grid_size", s.grid_size);
    out.addValue("cells", static_cast<double>(s.cells.size()));
    out.addValue("cells_left_out", s.cells_left_out);
    out.setReport(s.FullReport());
  });
}

const VolumeFromChangedVoxels::Options kDefaults;
const std::string kGrid = std::to_string(kDefaults.grid_size), kMinPoints = std::to_string(kDefaults.min_points_per_cell),
                  kHoleFill = std::to_string(kDefaults.hole_fill_distance);
const vc_param_desc kParams[] = {
    {"grid_size", VC_PARAM_DOUBLE, kGrid.c_str(), 0, 1e4, "ground cell size s, m; 0 = chosen from the voxels' leaf size"},
    {"min_points_per_cell", VC_PARAM_INT, kMinPoints.c_str(), 1, 1e9, "points of a date needed to measure a cell's height"},
    {"hole_fill_distance", VC_PARAM_DOUBLE, kHoleFill.c_str(), 0, 1e3, "how far a hole's height may come from, m"},
};
const char* const kVoxelFields[] = {"size", "score", "depth", "sign"};
const char* const kCellFields[] = {"reference_height", "target_height", "height_change"};
const vc_port_desc kInputs[] = {
    {"reference", "the earlier date", nullptr, 0},
    {"target", "the later date", nullptr, 0},
    {"changed_voxels", "the finest changed voxels (as the detect plugin returns them)", kVoxelFields, 4},
};
const vc_port_desc kOutputs[] = {{"cells", "one point per ground cell touched by change", kCellFields, 3}};
const vc_action kActions[] = {
    {"volume", "removed and added volumes, V = sum s^2 h over the ground cells of the changed voxels", kParams,
     sizeof kParams / sizeof kParams[0], kInputs, 3, kOutputs, 1, runVolume},
};
const vc_plugin kPlugin = {VOLCHANGE_PLUGIN_ABI_VERSION, "volume", "volumes from changed voxels (VolumeFromChangedVoxels)",
                           VOLCHANGE_VERSION, kActions, 1, sdk::releaseResult};

}  // namespace

}  // namespace volchange::plugins

extern "C" VC_EXPORT const vc_plugin* volchange_plugin_v1(void) { return &volchange::plugins::kPlugin; }
