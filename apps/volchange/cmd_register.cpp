// volchange register: progressive implicit registration of the dates of a manifest, with COLMAP text,
// poses.csv, sparse.ply per date and registration.json.

#include "command_line.h"
#include "register_dates.h"

#include <algorithm>
#include <thread>

namespace volchange::cli {
namespace {

using registration::readManifest;

int runRegister(const std::vector<std::string>& args) {
  return guarded("register", [&] {
    po::options_description options("options");
    options.add_options()("output,o", po::value<std::string>()->required(), "output folder")(
        "max-image-size", po::value<int>()->default_value(2000),
        "long side of the working images, px (0: original); unless given, a date of at most 3e8 pixels in all is "
        "measured at its original size")(
        "threads", po::value<int>()->default_value(static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))),
        "threads for features and matching (results do not depend on it)")(
        "import-colmap", po::value<std::string>(),
        "take the manifest's first date from this COLMAP text model (held fixed) instead of registering it");
    addRegistrationOptions(options);
    po::variables_map vm;
    if (!parse("register", "Registers the survey dates of MANIFEST (CSV: date,images,priors) into one frame.", options,
               {{"MANIFEST", 1}}, args, vm))
      return 0;
    RegisterSettings settings = registrationSettingsFrom(vm);
    settings.options.features.max_image_size = vm["max-image-size"].as<int>();
    if (!vm["max-image-size"].defaulted()) settings.options.full_size_pixels = 0.0;  // the size asked for, on every date
    settings.options.num_threads = std::max(1, vm["threads"].as<int>());
    if (vm.count("import-colmap")) settings.import_colmap = vm["import-colmap"].as<std::string>();
    registerDates(readManifest(vm["MANIFEST"].as<std::string>()), settings, vm["output"].as<std::string>());
    return 0;
  });
}

}  // namespace

VOLCHANGE_COMMAND("register", "register the images of survey dates into one frame (COLMAP text out)", runRegister);

}  // namespace volchange::cli
