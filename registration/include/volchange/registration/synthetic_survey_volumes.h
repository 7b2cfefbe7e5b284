#pragma once
/// \file
/// The true volume change between two dates of a synthetic survey, from the boxes of its scenes: what a
/// change detection on the survey's clouds must measure.
///
/// \code
///   SyntheticSurvey s = renderSurvey("/tmp/site", {0.0, 0.3}, Eigen::Vector3d::Zero(), 0.05, 1);
///   SyntheticVolumeChange truth = syntheticVolumeChange(s, 0, 1);   // truth.removed_m3: 30% of the building
/// \endcode

#include <volchange/registration/synthetic_survey.h>

namespace volchange::registration {

struct SyntheticVolumeChange {
  double removed_m3 = 0.0;  ///< solid on the earlier date, air on the later one
  double added_m3 = 0.0;    ///< air on the earlier date, solid on the later one
};

/// From the boxes of \p from and \p to (each scene's boxes must not overlap one another: throws Error
/// otherwise). Every box stands on the ground, so a solid is what a height change measures.
SyntheticVolumeChange syntheticVolumeChange(const SyntheticScene& from, const SyntheticScene& to);

/// The same between dates \p from and \p to (0-based) of \p survey, their scenes as renderSurvey built them.
SyntheticVolumeChange syntheticVolumeChange(const SyntheticSurvey& survey, int from, int to);

}  // namespace volchange::registration
