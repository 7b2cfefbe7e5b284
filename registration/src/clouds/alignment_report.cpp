#include <volchange/registration/alignment_report.h>

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iomanip>

namespace volchange::registration {

namespace {

nlohmann::json rows(const Eigen::Matrix4d& m) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) out.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return out;
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void writeTransformJson(const std::string& path, const AlignmentResult& r) {
  const Eigen::Vector3d e = r.transform.eulerAnglesDegrees();
  nlohmann::json j;
  j["model"] = transformModelName(r.model);
  j["matrix"] = rows(r.global().matrix());
  j["origin"] = vec(r.origin);
  j["local_matrix"] = rows(r.transform.matrix());
  j["translation"] = vec(r.transform.translation);
  j["rotation_degrees"] = {{"roll", e.x()}, {"pitch", e.y()}, {"yaw", e.z()}, {"angle", r.transform.rotationAngleDegrees()}};
  j["scale"] = r.transform.scale;
  j["rms_stable_m"] = r.rms;
  j["sigma_m"] = r.sigma;
  j["fraction_used"] = r.fraction_used;
  j["fraction_in_changed_space"] = r.changed_fraction;
  j["iterations"] = {{"coarse", r.coarse.iterations}, {"fine", r.fine_iterations}, {"rounds", r.rounds}};
  j["converged"] = r.converged;
  if (!r.fine.empty()) {
    // What the stable surfaces leave of each motion: a floor under the error, not its measure.
    const auto& d = r.fine.back().predicted_deviation;
    j["predicted_standard_deviation"] = {{"x_m", d(3)},          {"y_m", d(4)},         {"z_m", d(5)},
                                         {"roll_degrees", d(0)}, {"pitch_degrees", d(1)}, {"yaw_degrees", d(2)}};
  }
  {
    // The honest figures: the prediction widened where disjoint parts of the stable space, or the
    // delete-a-sector jackknife, disagree, and by what growing the change mask moves.
    const auto& d = r.standard_deviation;
    const auto& k = r.precision_inflation;
    const auto& m = r.precision_mask;
    j["standard_deviation"] = {{"x_m", d(3)},          {"y_m", d(4)},           {"z_m", d(5)},
                               {"roll_degrees", d(0)}, {"pitch_degrees", d(1)}, {"yaw_degrees", d(2)},
                               {"about", vec(r.deviation_centre + r.origin)}};
    j["precision_check"] = {{"parts", r.precision_parts},
                            {"jackknife_sectors", r.precision_sectors},
                            {"inflation", {k(0), k(1), k(2), k(3), k(4), k(5)}},
                            {"mask", {m(0), m(1), m(2), m(3), m(4), m(5)}}};
    // Samples a date of the fit the transform comes from (more where the rotation was the weak link).
    j["fine_samples"] = {{"count", r.fine_samples}, {"rotation_lever", r.rotation_lever}};
  }
  nlohmann::json motions = nlohmann::json::array();
  for (const auto& c : r.candidates) motions.push_back({{"matrix", rows(c.global.matrix())}, {"agreement", c.agreement}});
  j["motions_compared"] = motions;
  j["decided_by"] = r.decided_by;
  if (r.coarse.voxel > 0.0)
    j["coarse"] = {{"voxel_m", r.coarse.voxel},
                   {"matches", r.coarse.correspondences},
                   {"agreeing_matches", r.coarse.consensus},
                   {"overlap", r.coarse.overlap}};
  j["seconds"] = r.seconds;
  writeFileAtomically(path, [&](std::ostream& out) { out << std::setprecision(17) << j.dump(2) << "\n"; });
}

SimilarityTransform readTransformJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw FileError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.contains("matrix") || !j["matrix"].is_array() || j["matrix"].size() != 4)
    throw FileError(path, "matrix", "expected a 4x4 array");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const auto& row = j["matrix"][r];
    if (!row.is_array() || row.size() != 4) throw FileError(path, "matrix row " + std::to_string(r), "expected 4 numbers");
    for (int c = 0; c < 4; ++c) {
      if (!row[c].is_number()) throw FileError(path, "matrix row " + std::to_string(r), "expected 4 numbers");
      m(r, c) = row[c].get<double>();
    }
  }
  try {
    return SimilarityTransform::fromMatrix(m);
  } catch (const Error& e) {
    throw FileError(path, "matrix", e.what());
  }
}

}  // namespace volchange::registration
