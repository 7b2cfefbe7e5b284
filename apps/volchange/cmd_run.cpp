// volchange run MANIFEST -o OUTDIR: the whole method from images to volumes in one command. Every date of the
// `register` manifest registered (progressive implicit registration), densified (the dense matcher), then the
// series on the dense clouds, all in OUTDIR.

#include "command_line.h"
#include "detect_pair.h"
#include "register_dates.h"
#include "series_pipeline.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>
#include <volchange/common/progress.h>
#include <volchange/dense/densify.h>
#include <volchange/registration/colmap_text.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

namespace fs = std::filesystem;

namespace volchange::cli {
namespace {

using registration::ManifestDate;

/// The manifest's dates as a series: their names must be ISO dates, increasing (volumes per day need them);
/// each date's cloud is OUTDIR/DATE/dense.ply.
std::vector<SurveyEntry> seriesEntries(const std::vector<ManifestDate>& manifest, const std::string& manifest_path,
                                       const fs::path& outdir) {
  if (manifest.size() < 2) throw FileError(manifest_path, "", "a run needs at least two dates");
  std::vector<SurveyEntry> entries;
  for (const auto& d : manifest) {
    SurveyEntry e;
    e.date = d.name;
    if (!parseIsoDate(d.name, &e.day))
      throw FileError(manifest_path, "", "date '" + d.name +
                                             "' is not an ISO date (yyyy-mm-dd): `volchange run` measures the "
                                             "volumes per day between the dates");
    if (!entries.empty() && e.day <= entries.back().day)
      throw FileError(manifest_path, "", "dates must increase: " + e.date + " follows " + entries.back().date);
    e.path = (outdir / d.name / "dense.ply").string();
    entries.push_back(e);
  }
  return entries;
}

/// What the registration depends on: the options and, per date, its images and priors (name, size, time).
/// Equal to the record of an earlier run in the same folder: that run's registration is reused.
nlohmann::json registrationInputs(const std::vector<ManifestDate>& manifest, const RegisterSettings& settings) {
  const auto stamp = [](const std::string& path) {
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
    return nlohmann::json::array({fs::path(path).filename().string(), size, static_cast<long long>(time)});
  };
  nlohmann::json dates = nlohmann::json::array();
  for (const auto& d : manifest) {
    nlohmann::json images = nlohmann::json::array();
    for (const auto& path : registration::listImages(d.images_folder)) images.push_back(stamp(path));
    dates.push_back({{"date", d.name},
                     {"images_folder", fs::absolute(d.images_folder).string()},
                     {"images", images},
                     {"priors", d.priors_csv.empty() ? nlohmann::json() : stamp(d.priors_csv)}});
  }
  const auto& o = settings.options;
  return {{"dates", dates},
          {"strategy", static_cast<int>(o.strategy)},
          {"max_image_size", o.features.max_image_size},
          {"full_size_pixels", o.full_size_pixels},
          {"max_features", o.features.max_features},
          {"neighbours", o.neighbours_within},
          {"focal_px", settings.focal_px ? nlohmann::json(*settings.focal_px) : nlohmann::json()},
          {"gps_sigma_m", settings.gps_sigma_m}};
}

/// The dates of an earlier run's registration in \p outdir when it was made from \p inputs; empty otherwise.
std::vector<RegisteredDate> earlierRegistration(const fs::path& outdir, const std::vector<ManifestDate>& manifest,
                                                const nlohmann::json& inputs) {
  std::ifstream in(outdir / "run.json");
  if (!in) return {};
  const nlohmann::json record = nlohmann::json::parse(in, nullptr, false);
  if (record.is_discarded() || !record.contains("registration_inputs") || record["registration_inputs"] != inputs ||
      !fs::exists(outdir / "registration.json"))
    return {};
  std::vector<RegisteredDate> dates;
  for (const auto& d : manifest) {
    RegisteredDate r;
    r.name = d.name;
    r.images_folder = d.images_folder;
    r.sparse_folder = (outdir / d.name / "sparse").string();
    for (const char* file : {"cameras.txt", "images.txt", "points3D.txt"})
      if (!fs::exists(fs::path(r.sparse_folder) / file)) return {};
    dates.push_back(r);
  }
  return dates;
}

/// The number of images of a date's model (what its dense matching makes a depth map of).
int registeredImages(const RegisteredDate& date) {
  if (date.images_registered > 0) return date.images_registered;
  return static_cast<int>(
      registration::readColmapText(date.sparse_folder, date.images_folder, Eigen::Vector3d::Zero()).images.size());
}

/// One line on stderr per depth map done ("depth map 3/12") and one when fusion starts, prefixed with
/// \p prefix: a log of where a long date is, on a terminal or not.
ProgressCallback denseProgress(const std::string& prefix, int images, bool verbose) {
  if (!verbose) return {};
  struct State {
    std::mutex mutex;
    int depth_maps_done = 0;
    std::string last_stage;
  };
  auto state = std::make_shared<State>();
  return [=](const std::string& stage, double fraction) {
    const std::lock_guard<std::mutex> lock(state->mutex);
    const std::string name = stage.rfind("densify: ", 0) == 0 ? stage.substr(9) : stage;
    if (name == "depth maps") {
      const int done = std::min(images, static_cast<int>(std::floor(fraction * images + 1e-9)));
      if (done > state->depth_maps_done) {
        state->depth_maps_done = done;
        std::cerr << prefix << "depth map " << done << "/" << images << "\n";
      }
    } else if (name != state->last_stage) {
      std::cerr << prefix << name << "\n";
    }
    state->last_stage = name;
    return true;
  };
}

int runRun(const std::vector<std::string>& args) {
  return guarded("run", [&] {
    const dense::DensifyOptions dense_defaults;
    po::options_description options("options");
    options.add_options()("output,o", po::value<std::string>()->required(), "output folder (created if needed)")(
        "max-image-size", po::value<int>()->default_value(dense_defaults.max_image_size),
        "long side of the images the dense matching works on, px (0: original)")(
        "register-max-image-size", po::value<int>()->default_value(2000),
        "long side of the working images of the registration, px (0: original); unless given, a date of at most "
        "3e8 pixels in all is registered at its original size");
    addRegistrationOptions(options);
    addDetectOptions(options);  // --threads among them: used by every stage
    po::variables_map vm;
    if (!parse("run",
               "The whole method from images to volumes. MANIFEST is the manifest of `volchange register` (CSV\n"
               "'date,images,priors'; here each date must be an ISO date, yyyy-mm-dd, in increasing order).\n"
               "Writes into OUTDIR:\n"
               "  1. what `volchange register` writes: DATE/sparse/ (COLMAP text), DATE/poses.csv, DATE/sparse.ply,\n"
               "     registration.json;\n"
               "  2. DATE/dense.ply, what `volchange densify DATE/sparse IMAGES -o DATE/dense.ply` writes, with its\n"
               "     depth maps in DATE/depth/;\n"
               "  3. what `volchange series` writes on the dense clouds: volumes.csv, volumes.json, volumes.svg,\n"
               "     changes_by_date.ply, the renderings and one FROM_TO/ folder per interval.\n"
               "A rerun in the same OUTDIR reuses the registration when the images, priors and registration\n"
               "options are unchanged (run.json records them), and the depth maps of the images whose cameras\n"
               "did not change. Each output file is written whole or not at all; a failing stage leaves the\n"
               "outputs of an earlier run of that stage as they were. Progress on stderr (stage, date, image).",
               options, {{"MANIFEST", 1}}, args, vm))
      return 0;
    const std::string manifest_path = vm["MANIFEST"].as<std::string>();
    const fs::path outdir(vm["output"].as<std::string>());
    const bool verbose = showProgress(vm);
    const int threads =
        vm["threads"].as<int>() > 0 ? vm["threads"].as<int>() : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

    RegisterSettings reg = registrationSettingsFrom(vm);
    reg.options.features.max_image_size = vm["register-max-image-size"].as<int>();
    if (!vm["register-max-image-size"].defaulted()) reg.options.full_size_pixels = 0.0;
    reg.options.num_threads = threads;
    dense::DensifyOptions dense_options;
    dense_options.max_image_size = vm["max-image-size"].as<int>();
    dense_options.threads = threads;
    std::string why;
    if (!dense_options.IsValid(&why)) throw po::error(why);
    SeriesSettings series;
    series.detect = detectOptionsFrom(vm);
    series.cloud_extension = cloudOutputExtension(vm);
    series.verbose = verbose;
    series.command = "run";

    // Every input is checked before the first stage starts: a bad date name fails now, not after an hour.
    const std::vector<ManifestDate> manifest = registration::readManifest(manifest_path);
    const std::vector<SurveyEntry> entries = seriesEntries(manifest, manifest_path, outdir);
    std::error_code ec;
    fs::create_directories(outdir, ec);
    if (ec) throw FileError(outdir.string(), "", "cannot create the output folder: " + ec.message());
    const auto stage = [&](const std::string& line) {
      if (verbose) std::cerr << "volchange run: " << line << "\n";
    };

    // 1. Registration, unless an earlier run here registered the same inputs the same way.
    const nlohmann::json inputs = registrationInputs(manifest, reg);
    std::vector<RegisteredDate> dates = earlierRegistration(outdir, manifest, inputs);
    if (!dates.empty()) {
      stage("[1/3] registration: reused from " + (outdir / "registration.json").string() +
            " (images, priors and options unchanged)");
    } else {
      reg.on_date = [&](std::size_t d, std::size_t n) {
        stage("[1/3] registration: date " + manifest[d].name + " (" + std::to_string(d + 1) + "/" +
              std::to_string(n) + ", " + std::to_string(registration::listImages(manifest[d].images_folder).size()) +
              " images)");
      };
      fs::remove(outdir / "run.json", ec);  // its record stands for the registration files only once they are all written
      dates = registerDates(manifest, reg, outdir.string());
      writeFileAtomically((outdir / "run.json").string(), [&](std::ostream& o) {
        o << nlohmann::json{{"registration_inputs", inputs}}.dump(1) << "\n";
      });
    }

    // 2. A dense cloud per date.
    for (std::size_t d = 0; d < dates.size(); ++d) {
      const std::string label = "[2/3] densify: date " + dates[d].name + " (" + std::to_string(d + 1) + "/" +
                                std::to_string(dates.size()) + ")";
      stage(label);
      const int images = registeredImages(dates[d]);
      const dense::DensifySummary s =
          dense::densify(dates[d].sparse_folder, dates[d].images_folder, entries[d].path, dense_options,
                         denseProgress("volchange run: " + label + ": ", images, verbose));
      std::cout << dates[d].name << ": " << s.BriefReport() << "\n";
    }

    // 3. The series on the dense clouds.
    stage("[3/3] series: " + std::to_string(entries.size() - 1) + " interval(s)");
    std::cout << volumesTable(runSeriesPipeline(entries, series, outdir.string())) << "outputs in " << outdir.string()
              << "\n";
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("run", "from the images of survey dates to volumes: register, densify, series", runRun);

}  // namespace volchange::cli
