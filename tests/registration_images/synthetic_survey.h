#pragma once
// Three synthetic survey dates written to disk once per test binary: images, priors with 2 m GPS noise,
// and the true cameras, shared by the tests that need them.

#include <volchange/registration/progressive_implicit_registration.h>
#include <volchange/registration/similarity_datum.h>
#include <volchange/registration/synthetic_uav_block.h>

#include <string>
#include <vector>

namespace volchange::test {

struct SyntheticDate {
  std::string name;
  std::string folder;       // images
  std::string priors_csv;   // image,x,y,z,sigma_m
  std::vector<registration::SyntheticCamera> truth;
  registration::DateInput input;  // images with their noisy priors and an initial focal length 4% off
};

struct SyntheticSurvey {
  registration::SyntheticSceneOptions scene;
  registration::SyntheticBlockOptions flight;
  std::vector<double> removed_fraction;  // per date
  Eigen::Vector3d crate_offset_after_date1;
  std::vector<SyntheticDate> dates;
  std::string root;
};

/// Renders (once) and returns the survey: dates "d1", "d2", "d3", 30% then 55% of the building removed,
/// the crate moved 2 m after date 1, GPS priors with \p sigma 2 m noise.
const SyntheticSurvey& syntheticSurvey();

/// Renders a survey with the given removed fractions into \p root (for the strategy comparison).
SyntheticSurvey renderSurvey(const std::string& root, const std::vector<double>& removed_fraction,
                             const Eigen::Vector3d& crate_offset, double gps_sigma_m, unsigned gps_seed);

/// Camera-centre and rotation errors of each date after the similarity that best aligns date 1 to the
/// truth (the only datum information a GPS-free reference would give).
struct DateAccuracy {
  double mean_centre_error_m = 0.0;
  double max_centre_error_m = 0.0;
  double median_rotation_error_deg = 0.0;
  int registered = 0;
};
std::vector<DateAccuracy> accuracyAfterDate1Similarity(const registration::ProgressiveImplicitRegistration& reg,
                                                       const SyntheticSurvey& survey,
                                                       registration::Similarity* date1_to_truth = nullptr);

}  // namespace volchange::test
