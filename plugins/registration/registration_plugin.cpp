// The volchange plugin "registration": change-robust alignment of a later date onto a reference, and
// point-to-plane accuracy of a cloud against a reference (volchange::registration).
#include <volchange/common/error.h>
#include <volchange/plugins/plugin_sdk.h>
#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/point_to_plane_accuracy.h>

#include <cmath>

namespace volchange::plugins {

namespace {

using registration::AlignmentOptions;
using registration::PointToPlaneAccuracy;

registration::TransformModel modelFrom(const std::string& name) {
  if (name == "rigid") return registration::TransformModel::Rigid;
  if (name == "similarity") return registration::TransformModel::Similarity;
  throw Error("parameter 'model': '" + name + "' is neither rigid nor similarity");
}

vc_status runAlign(const vc_run_args* args, vc_result* result) {
  return sdk::runAction(args, result, [](const sdk::ActionContext& in, sdk::ActionResult& out) {
    const PointCloud& reference = in.input(0);
    PointCloud target = in.input(1);
    target.setShift(reference.shift);
    AlignmentOptions o;
    o.model = modelFrom(in.param("model"));
    o.max_offset = in.number("max_offset");
    o.coarse = in.flag("coarse");
    o.detect_change = in.flag("detect_change");
    o.progress = in.progress();
    const registration::AlignmentResult a = registration::alignToReference(reference, target, o);
    out.addCloud("aligned", registration::applyAlignment(target, a));
    const Eigen::Matrix4d m = a.global().matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) out.addValue("m" + std::to_string(r) + std::to_string(c), m(r, c));
    out.addValue("scale", a.transform.scale);
    out.addValue("rms", a.rms);
    out.addValue("changed_fraction", a.changed_fraction);
    out.addValue("converged", a.converged ? 1.0 : 0.0);
    out.setReport(a.FullReport());
  });
}

vc_status runAccuracy(const vc_run_args* args, vc_result* result) {
  return sdk::runAction(args, result, [](const sdk::ActionContext& in, sdk::ActionResult& out) {
    PointCloud cloud = in.input(0);
    PointCloud reference = in.input(1);
    reference.setShift(cloud.shift);
    PointToPlaneAccuracy::Options o;
    o.neighbours = static_cast<int>(in.integer("neighbours"));
    o.remove_offset = in.flag("remove_offset");
    o.progress = in.progress();
    PointToPlaneAccuracy accuracy;
    accuracy.setOptions(o);
    accuracy.setInputCloud(cloud);
    accuracy.setReferenceCloud(reference);
    const PointToPlaneAccuracy::Summary s = accuracy.compute();
    ScalarField& d = cloud.addField("distance", FieldType::Float64);
    d.values = accuracy.distances();
    out.addCloud("cloud", std::move(cloud));
    out.addValue("measured", static_cast<double>(s.measured));
    out.addValue("mean", s.signed_distance.mean);
    out.addValue("std", s.signed_distance.std);
    out.addValue("rms", s.signed_distance.rms);
    out.addValue("median_abs", s.absolute_distance.median);
    out.addValue("p95_abs", s.absolute_distance.p95);
    out.setReport(s.FullReport());
  });
}

const AlignmentOptions kAlign;
const PointToPlaneAccuracy::Options kAccuracy;
const std::string kMaxOffset = std::to_string(kAlign.max_offset), kNeighbours = std::to_string(kAccuracy.neighbours);
const char* boolText(bool b) { return b ? "true" : "false"; }

const vc_param_desc kAlignParams[] = {
    {"model", VC_PARAM_STRING, registration::transformModelName(kAlign.model), 1, 0, "rigid or similarity"},
    {"max_offset", VC_PARAM_DOUBLE, kMaxOffset.c_str(), 0, 1e6, "largest displacement expected between the dates, m; 0 = unbounded"},
    {"coarse", VC_PARAM_BOOL, boolText(kAlign.coarse), 1, 0, "run the global stage before the fine one"},
    {"detect_change", VC_PARAM_BOOL, boolText(kAlign.detect_change), 1, 0, "leave changed space out of the fit"},
};
const vc_param_desc kAccuracyParams[] = {
    {"neighbours", VC_PARAM_INT, kNeighbours.c_str(), 3, 1000, "reference points of each local plane"},
    {"remove_offset", VC_PARAM_BOOL, boolText(kAccuracy.remove_offset), 1, 0, "fit and remove a rigid offset first"},
};
const char* const kDistance[] = {"distance"};
const vc_port_desc kAlignInputs[] = {{"reference", "the fixed date", nullptr, 0}, {"target", "the date to align", nullptr, 0}};
const vc_port_desc kAlignOutputs[] = {{"aligned", "the target moved onto the reference", nullptr, 0}};
const vc_port_desc kAccuracyInputs[] = {{"cloud", "the cloud measured", nullptr, 0},
                                        {"reference", "the reference surface", nullptr, 0}};
const vc_port_desc kAccuracyOutputs[] = {{"cloud", "the cloud with its signed point-to-plane distance (NaN: not measured)", kDistance, 1}};
const vc_action kActions[] = {
    {"align", "change-robust alignment of the target onto the reference (values m00..m23: the global 3x4 map)",
     kAlignParams, 4, kAlignInputs, 2, kAlignOutputs, 1, runAlign},
    {"accuracy", "signed point-to-plane distances of a cloud to a reference and their statistics", kAccuracyParams, 2,
     kAccuracyInputs, 2, kAccuracyOutputs, 1, runAccuracy},
};
const vc_plugin kPlugin = {VOLCHANGE_PLUGIN_ABI_VERSION, "registration",
                           "cloud alignment and accuracy (ChangeRobustAlignment, PointToPlaneAccuracy)", VOLCHANGE_VERSION,
                           kActions, 2, sdk::releaseResult};

}  // namespace

}  // namespace volchange::plugins

extern "C" VC_EXPORT const vc_plugin* volchange_plugin_v1(void) { return &volchange::plugins::kPlugin; }
