#pragma once
/// \file
/// A synthetic multi-date survey written to disk (images, priors CSVs with GPS noise) with its true
/// cameras, and the accuracy of a registration of it after aligning date 1 to the truth: what the tests
/// and the strategy benchmark measure.
///
/// \code
///   SyntheticSurvey s = renderSurvey("/tmp/site", {0.0, 0.3, 0.55}, Eigen::Vector3d(2, 0, 0), 2.0, 42);
///   for (const auto& d : s.dates) reg.addDate(d.input);
///   auto accuracy = accuracyAfterDate1Similarity(reg, s);
/// \endcode

#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>
#include <volchange/registration/synthetic_uav_block.h>

#include <string>
#include <vector>

namespace volchange::registration {

struct SyntheticDate {
  std::string name;
  std::string folder;       ///< images
  std::string priors_csv;   ///< image,x,y,z,sigma_m
  std::vector<SyntheticCamera> truth;
  DateInput input;          ///< images with their noisy priors and an initial focal length 4% off
};

struct SyntheticSurvey {
  SyntheticSceneOptions scene;
  SyntheticBlockOptions flight;
  std::vector<double> removed_fraction;  ///< per date
  Eigen::Vector3d crate_offset_after_date1 = Eigen::Vector3d::Zero();
  std::vector<SyntheticDate> dates;
  std::string root;
};

/// Renders one date per entry of \p removed_fraction into \p root/d1, d2, ... (images already there are
/// kept), the crate moved by \p crate_offset after date 1, priors with \p gps_sigma_m noise per axis, each
/// date flown as \p flight says, over the site \p scene describes. Images render on \p num_threads threads
/// (the same images whatever the count). \p root is the cache of one scene: give another scene another root.
SyntheticSurvey renderSurvey(const std::string& root, const std::vector<double>& removed_fraction,
                             const Eigen::Vector3d& crate_offset, double gps_sigma_m, unsigned gps_seed,
                             const SyntheticBlockOptions& flight = SyntheticBlockOptions(), int num_threads = 2,
                             const SyntheticSceneOptions& scene = SyntheticSceneOptions());

/// Camera-centre and rotation errors of each date after the similarity that best aligns date 1 to the
/// truth (the only datum information a GPS-free reference would give).
struct DateAccuracy {
  double mean_centre_error_m = 0.0;
  /// The error of each centre relative to the nearest registered date-1 centre (estimated minus true
  /// offset, after the similarity): how well the date follows date 1 where it is, errors of date 1 that
  /// the date shares cancelling. What a change detection between the two dates sees. 0 for date 1.
  double mean_relative_centre_error_m = 0.0;
  /// The mean of (estimated - true) centre: the part of the error common to the date's images, a shift
  /// of the whole date (from a focal length that trades off against the flying height, for instance).
  Eigen::Vector3d mean_centre_offset_m = Eigen::Vector3d::Zero();
  double max_centre_error_m = 0.0;
  double median_rotation_error_deg = 0.0;
  int registered = 0;
};
std::vector<DateAccuracy> accuracyAfterDate1Similarity(const ProgressiveImplicitRegistration& reg,
                                                       const SyntheticSurvey& survey,
                                                       Similarity* date1_to_truth = nullptr);

}  // namespace volchange::registration
