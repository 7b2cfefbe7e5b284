#pragma once
// The synthetic survey the tests share, rendered once per test binary.

#include <volchange/registration/synthetic_survey.h>

namespace volchange::test {

using registration::SyntheticDate;
using registration::SyntheticSurvey;
using registration::DateAccuracy;
using registration::accuracyAfterDate1Similarity;

/// Dates "d1", "d2", "d3": 0, 30% then 55% of the building removed, the crate moved 2 m after date 1,
/// GPS priors with 2 m noise.
const SyntheticSurvey& syntheticSurvey();

}  // namespace volchange::test
