#include "register_dates.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/common/progress.h>
#include <volchange/registration/colmap_text.h>
#include <volchange/registration/date_export.h>
#include <volchange/registration/image_priors.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;

namespace volchange::cli {

using namespace volchange::registration;

namespace {

// The frame every date shares: priors CSVs are in a projected frame kept relative to a round shift;
// EXIF GPS goes to East-North-Up metres about a rounded origin. Both are stored in registration.json
// so that a later run adding a date uses the same frame.
struct ProjectFrame {
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  std::optional<LocalTangentFrame> enu;
  bool from_csv = false;
  bool set = false;
};

DateInput makeDateInput(const ManifestDate& date, ProjectFrame& frame, std::optional<double> focal_override,
                        double default_sigma) {
  DateInput input;
  input.name = date.name;
  const auto images = listImages(date.images_folder);
  std::map<std::string, PositionPrior> csv;
  if (!date.priors_csv.empty()) csv = readPriorsCsv(date.priors_csv, default_sigma);
  const bool from_csv = !date.priors_csv.empty();
  if (frame.set && frame.from_csv != from_csv)
    throw Error("date " + date.name + ": all dates must give their GPS the same way (a priors CSV, or the images' EXIF)");
  int without_gps = 0;
  for (const auto& path : images) {
    ImageInput in;
    in.path = path;
    in.name = fs::path(path).filename().string();
    const ExifInfo exif = readExif(path);
    in.focal_px = focal_override ? focal_override : exif.focal_px;
    if (from_csv) {
      const auto it = csv.find(in.name);
      if (it != csv.end()) in.prior = it->second;
    } else if (exif.has_gps) {
      if (!frame.enu) {
        // Origin rounded to 0.001 degree (about 100 m): a readable number, the same for every date.
        frame.enu.emplace(std::round(exif.latitude * 1000.0) / 1000.0, std::round(exif.longitude * 1000.0) / 1000.0,
                          std::round(exif.altitude));
      }
      in.prior.centre = frame.enu->toLocal(exif.latitude, exif.longitude, exif.altitude);
      in.prior.sigma_m = default_sigma;
      in.prior.valid = true;
    }
    without_gps += in.prior.valid ? 0 : 1;
    input.images.push_back(in);
  }
  if (without_gps == static_cast<int>(images.size()))
    throw FileError(from_csv ? date.priors_csv : date.images_folder, "",
                    from_csv ? "no image of date " + date.name + " is listed in the priors file"
                             : "no image of date " + date.name + " has GPS in its EXIF: give a priors CSV in the manifest");
  if (from_csv && !frame.set) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& in : input.images)
      if (in.prior.valid) {
        mean += in.prior.centre;
        ++n;
      }
    frame.shift = ((mean / n) / 100.0).array().round() * 100.0;
  }
  frame.from_csv = from_csv;
  frame.set = true;
  for (auto& in : input.images)
    if (in.prior.valid && from_csv) in.prior.centre -= frame.shift;
  return input;
}

nlohmann::json dateJson(const DateSummary& s, const ImageBlock& model) {
  nlohmann::json images = nlohmann::json::array();
  for (const auto& im : model.images) images.push_back({{"name", im.name}, {"registered", im.registered}, {"note", im.note}});
  return {{"date", s.name},
          {"images_given", s.images_given},
          {"images_registered", s.images_registered},
          {"tie_points", s.tie_points},
          {"cross_date_tie_points", s.cross_date_tie_points},
          {"observations_rejected", s.observations_rejected},
          {"reprojection_rmse_px", s.reprojection_rmse_px},
          {"seconds", s.seconds},
          {"initial_pairs_tried", s.initial_pairs_tried},
          {"failed_adjustments", s.failed_adjustments},
          {"linear_solver_failures", s.linear_solver_failures},
          {"pairs_matched", s.pairs_matched},
          {"pairs_tried", s.pairs_tried},
          {"datum_rotation_sigma_deg", s.datum_rotation_sigma_deg},
          {"images_re_estimated", s.checks.re_estimated},
          {"images_rejected_by_checks", s.checks.unregistered},
          {"pose_checks", s.checks.messages},
          {"cross_date_consensus", s.consensus.message},
          {"images", images}};
}

}  // namespace

void addRegistrationOptions(po::options_description& options) {
  options.add_options()(
      "max-features", po::value<int>()->default_value(8000), "SIFT features kept per image (the strongest)")(
      "neighbours", po::value<int>()->default_value(10),
      "each image is matched with this many nearest images (by GPS) of its date and of the previous one")(
      "focal-px", po::value<double>(), "initial focal length in pixels of the original images (overrides EXIF)")(
      "principal-point", po::value<std::string>(),
      "X,Y: the principal point in pixels of the original images, from a calibration (default: the image centre); "
      "self-calibration holds it there (a few images cannot tell it from a tilt of every pose)")(
      "strategy", po::value<std::string>()->default_value("progressive"),
      "progressive (the method), joint (one BA over all dates) or independent-gps (each date on its own GPS)")(
      "gps-sigma", po::value<double>()->default_value(5.0),
      "GPS accuracy in metres for EXIF positions and priors rows without sigma_m");
}

RegisterSettings registrationSettingsFrom(const po::variables_map& vm) {
  RegisterSettings settings;
  ProgressiveImplicitRegistration::Options& opt = settings.options;
  const std::string strategy = vm["strategy"].as<std::string>();
  if (strategy == "progressive") opt.strategy = RegistrationStrategy::Progressive;
  else if (strategy == "joint") opt.strategy = RegistrationStrategy::JointAdjustment;
  else if (strategy == "independent-gps") opt.strategy = RegistrationStrategy::IndependentGps;
  else throw po::error("--strategy must be progressive, joint or independent-gps");
  opt.features.max_features = vm["max-features"].as<int>();
  opt.neighbours_within = opt.neighbours_across = vm["neighbours"].as<int>();
  settings.verbose = showProgress(vm);
  opt.progress = terminalProgress(settings.verbose);
  if (vm.count("focal-px")) settings.focal_px = vm["focal-px"].as<double>();
  if (settings.focal_px && !(*settings.focal_px > 0.0)) throw po::error("--focal-px must be positive");
  if (vm.count("principal-point")) {
    const std::string text = vm["principal-point"].as<std::string>();
    std::istringstream in(text);
    double x = 0.0, y = 0.0;
    char comma = 0;
    if (!(in >> x >> comma >> y) || comma != ',' || !(in >> std::ws).eof())
      throw po::error("--principal-point must be X,Y in pixels, not '" + text + "'");
    settings.principal_point_px = Eigen::Vector2d(x, y);
  }
  settings.gps_sigma_m = vm["gps-sigma"].as<double>();
  if (!(settings.gps_sigma_m > 0.0)) throw po::error("--gps-sigma must be positive");
  return settings;
}

std::vector<RegisteredDate> registerDates(const std::vector<ManifestDate>& manifest, const RegisterSettings& settings,
                                          const std::string& outdir) {
  ProgressiveImplicitRegistration reg;
  reg.setOptions(settings.options);

  ProjectFrame frame;
  std::vector<RegisteredDate> registered;
  std::size_t first = 0;
  nlohmann::json dates = nlohmann::json::array();
  if (!settings.import_colmap.empty()) {
    // The reference's own frame, kept relative to a round shift: later dates' priors CSVs must be in it.
    const std::string& model = settings.import_colmap;
    const ImageBlock global = readColmapText(model, manifest.front().images_folder, Eigen::Vector3d::Zero());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& im : global.images) mean += im.pose.centre();
    frame.shift = ((mean / static_cast<double>(global.images.size())) / 100.0).array().round() * 100.0;
    frame.set = frame.from_csv = true;
    reg.addRegisteredDate(manifest.front().name, readColmapText(model, manifest.front().images_folder, frame.shift));
    dates.push_back({{"date", manifest.front().name}, {"imported_from", model},
                     {"images_registered", reg.date(0).registeredCount()}});
    first = 1;
  }
  for (std::size_t d = first; d < manifest.size(); ++d) {
    if (settings.on_date) settings.on_date(d, manifest.size());
    DateInput input = makeDateInput(manifest[d], frame, settings.focal_px, settings.gps_sigma_m);
    for (auto& im : input.images) im.principal_point_px = settings.principal_point_px;
    const DateSummary& s = reg.addDate(input);
    if (settings.verbose) std::cerr << "\n";
    std::cout << s.BriefReport() << "\n";
    for (const auto& m : s.checks.messages) std::cout << "  " << m << "\n";
    // The date goes on without them, but the user is told which and why.
    for (const auto& im : reg.date(reg.dateCount() - 1).images)
      if (!im.registered)
        std::cerr << "warning: date " << s.name << ": " << im.name << " not registered: " << im.note << "\n";
  }
  // Written once every date is done: the joint strategy changes earlier dates when a date is added.
  for (int d = static_cast<int>(first); d < reg.dateCount(); ++d) {
    const std::string folder = outdir + "/" + reg.dateName(d);
    writeColmapText(folder + "/sparse", reg.date(d), frame.shift);
    writePosesCsv(folder + "/poses.csv", reg.date(d), frame.shift);
    writeTiePoints(folder + "/sparse.ply", reg.date(d), frame.shift);
    dates.push_back(dateJson(reg.summaries()[d], reg.date(d)));
    const DateSummary& s = reg.summaries()[d];
    registered.push_back({reg.dateName(d), manifest[d].images_folder, folder + "/sparse", s.images_given,
                          s.images_registered});
  }
  nlohmann::json report = {{"strategy", strategyName(settings.options.strategy)},
                           {"shift", {frame.shift.x(), frame.shift.y(), frame.shift.z()}},
                           {"dates", dates}};
  if (frame.enu) report["enu_origin"] = {frame.enu->origin().x(), frame.enu->origin().y(), frame.enu->origin().z()};
  writeFileAtomically(outdir + "/registration.json", [&](std::ostream& o) { o << report.dump(2) << "\n"; });
  return registered;
}

}  // namespace volchange::cli
