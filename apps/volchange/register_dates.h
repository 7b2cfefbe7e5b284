#pragma once
// The registration of a manifest's dates that `volchange register` and `volchange run` share: the project frame
// (priors CSV or EXIF GPS), the progressive registration, and what is written per date.

#include "command_line.h"

#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/registration_manifest.h>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace volchange::cli {

struct RegisterSettings {
  registration::ProgressiveImplicitRegistration::Options options;
  std::optional<double> focal_px;  ///< overrides EXIF
  /// A calibrated principal point (pixels of the original images); unset: the image centre.
  std::optional<Eigen::Vector2d> principal_point_px;
  double gps_sigma_m = 5.0;        ///< for EXIF positions and priors rows without sigma_m
  std::string import_colmap;       ///< the first date from this COLMAP text model (held fixed); empty: none
  bool verbose = true;             ///< a line on stderr after each date's progress
  /// Called before each date is registered with its index in the manifest and the number of dates.
  std::function<void(std::size_t date, std::size_t dates)> on_date;
};

/// --max-features, --neighbours, --focal-px, --principal-point, --strategy, --gps-sigma (what register and run share).
void addRegistrationOptions(po::options_description& options);
/// Those options, checked; progress on stderr unless --quiet. The image size, threads and import are the
/// caller's.
RegisterSettings registrationSettingsFrom(const po::variables_map& vm);

struct RegisteredDate {
  std::string name;
  std::string images_folder;
  std::string sparse_folder;  ///< OUTDIR/NAME/sparse (COLMAP text, global coordinates)
  int images_given = 0, images_registered = 0;
};

/// Registers every date of \p manifest and writes into \p outdir: NAME/sparse/ (COLMAP text), NAME/poses.csv,
/// NAME/sparse.ply per date and registration.json, each file written atomically once every date is registered
/// (nothing is written when a date fails). Prints each date's brief report on stdout, and each image left out
/// with its reason on stderr.
std::vector<RegisteredDate> registerDates(const std::vector<registration::ManifestDate>& manifest,
                                          const RegisterSettings& settings, const std::string& outdir);

}  // namespace volchange::cli
