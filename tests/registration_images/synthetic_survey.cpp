#include "synthetic_survey.h"

#include <test_support.h>

namespace volchange::test {

const SyntheticSurvey& syntheticSurvey() {
  // Kept for the whole run (the folder is removed at exit), rendered once for all the tests.
  static TempDir dir;
  static const SyntheticSurvey survey = registration::renderSurvey(dir.path(), {0.0, 0.3, 0.55}, Eigen::Vector3d(2.0, 0.0, 0.0), 2.0, 42u);
  return survey;
}

}  // namespace volchange::test
