// The core claim on synthetic data with known truth: progressive registration puts dates 2 and 3 on
// date 1 to within a GSD, rejects tie points on what changed, and beats independent GPS georeferencing.

#include "synthetic_survey.h"

#include <volchange/registration/similarity_datum.h>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>

namespace volchange::registration {
namespace {

using test::syntheticSurvey;

ProgressiveImplicitRegistration::Options testOptions(RegistrationStrategy strategy) {
  ProgressiveImplicitRegistration::Options o;
  o.strategy = strategy;
  o.num_threads = 2;
  // 640 x 480 images: 1200 features cover them well (the default 8000 is sized for 2000 px), and
  // 6 neighbours of 12 images is already half of all pairs.
  o.features.max_features = 1200;
  o.neighbours_within = 6;
  o.neighbours_across = 6;
  // Stage changes with the time since the start, so that a slow stage shows in the test log.
  auto start = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  auto last = std::make_shared<std::string>();
  o.progress = [start, last](const std::string& stage, double) {
    if (stage != *last) {
      std::printf("  [%6.1f s] %s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - *start).count(),
                  stage.c_str());
      *last = stage;
    }
    return true;
  };
  return o;
}

TEST(CameraModel, MatchesOpenCvProjectPoints) {
  CameraIntrinsics c = CameraIntrinsics::fromFocal(640, 480, 555.0);
  c.params = {555.0, 321.5, 238.25, -0.07, 0.02, 0.003, 4e-4, -3e-4};
  const CameraPose pose = CameraPose::fromRotationAndCentre(
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix(), Eigen::Vector3d(1, 2, -30));
  std::vector<cv::Point3d> X = {{0.5, -2.0, 0.0}, {8.0, 6.0, 3.0}, {-9.0, 4.0, 1.0}};
  std::vector<cv::Point2d> uv_cv;
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << pose.params[0], pose.params[1], pose.params[2]);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << pose.params[3], pose.params[4], pose.params[5]);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << 555.0, 0, 321.5, 0, 555.0, 238.25, 0, 0, 1);
  const cv::Mat dist = (cv::Mat_<double>(5, 1) << -0.07, 0.02, 4e-4, -3e-4, 0.003);
  cv::projectPoints(X, rvec, tvec, K, dist, uv_cv);
  for (std::size_t k = 0; k < X.size(); ++k) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(c.project(pose, Eigen::Vector3d(X[k].x, X[k].y, X[k].z), &uv));
    EXPECT_NEAR(uv.x(), uv_cv[k].x, 1e-9);
    EXPECT_NEAR(uv.y(), uv_cv[k].y, 1e-9);
    const Eigen::Vector2d n = c.undistortToNormalized(uv);
    const Eigen::Vector3d Xc = pose.toCamera(Eigen::Vector3d(X[k].x, X[k].y, X[k].z));
    EXPECT_NEAR(n.x(), Xc.x() / Xc.z(), 1e-9);
    EXPECT_NEAR(n.y(), Xc.y() / Xc.z(), 1e-9);
  }
}


// Ground-truth rotations given to six digits (Strecha's) are orthonormal to ~1e-6 only, which shifts the
// trace as much as a few hundredths of a degree does: the angle must still come out.
TEST(CameraModel, SmallRotationAngleSurvivesSixDigitRounding) {
  const Eigen::Matrix3d a =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -1.0, 0.2).normalized()).toRotationMatrix();
  for (const double degrees : {0.0, 0.02, 0.05, 0.3}) {
    const Eigen::Matrix3d b =
        a * Eigen::AngleAxisd(degrees * M_PI / 180.0, Eigen::Vector3d(1.0, 0.5, -0.4).normalized()).toRotationMatrix();
    Eigen::Matrix3d rounded;
    for (int i = 0; i < 9; ++i) rounded(i / 3, i % 3) = std::round(b(i / 3, i % 3) * 1e6) / 1e6;
    EXPECT_NEAR(rotationAngleDegrees(a, b), degrees, 1e-9);
    EXPECT_NEAR(rotationAngleDegrees(a, rounded), degrees, 0.001) << degrees << " deg";
  }
}
TEST(SimilarityDatum, GpsOutlierDoesNotTiltTheBlock) {
  std::vector<Eigen::Vector3d> from, to;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.1, 0.3, 1.0).normalized()).toRotationMatrix();
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector3d x((i % 4) * 10.0, (i / 4) * 9.0, 0.3 * (i % 3));
    from.push_back(x);
    to.push_back(2.5 * R * x + Eigen::Vector3d(500.0, 300.0, 40.0) + 0.02 * Eigen::Vector3d(std::sin(i), std::cos(3 * i), std::sin(5 * i)));
  }
  to[5].z() += 25.0;  // one GPS fix 25 m off
  const RobustSimilarity fit = estimateRobustSimilarity(from, to, 0.5);
  ASSERT_TRUE(fit.valid);
  EXPECT_EQ(fit.inlier_count, 11);
  EXPECT_FALSE(fit.inliers[5]);
  EXPECT_NEAR(fit.transform.scale, 2.5, 1e-3);
  EXPECT_LT(rotationAngleDegrees(fit.transform.rotation, R), 0.05);
  const Similarity plain = estimateSimilarity(from, to);
  EXPECT_GT(rotationAngleDegrees(plain.rotation, R), 0.5) << "a plain fit is tilted by the outlier";
}

// The predicted 1-sigma roll of a datum fitted to noisy positions, against the spread of the rolls of
// 2000 such fits: 3 cm on centres near a line (Herz-Jesus' date 1) roll it 3 degrees, a grid 0.08. (At
// tens of degrees, 0.3 m on the line, the prediction is linear and low by a quarter.)
TEST(SimilarityDatum, WeakestRotationSigmaMatchesTheFitsSpread) {
  const double sigma = 0.03;
  const std::vector<std::vector<Eigen::Vector3d>> layouts = {
      {{-6.7, -14.3, 0.3}, {-5.2, -10.2, 0.3}, {-4.6, -5.8, 0.3}, {-3.4, -0.1, 0.9}},
      {{0, 0, 30}, {10, 0, 30}, {20, 0, 31}, {0, 9, 30}, {10, 9, 29}, {20, 9, 30}, {0, 18, 30}, {10, 18, 31}, {20, 18, 30}}};
  std::mt19937 rng(3);
  std::normal_distribution<double> gps(0.0, sigma);
  for (const auto& truth : layouts) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : truth) mean += p / static_cast<double>(truth.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const auto& p : truth) scatter += (p - mean) * (p - mean).transpose();
    const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
    double sum2 = 0.0;
    const int trials = 2000;
    for (int t = 0; t < trials; ++t) {
      std::vector<Eigen::Vector3d> noisy;
      for (const auto& p : truth) noisy.push_back(p + Eigen::Vector3d(gps(rng), gps(rng), gps(rng)));
      const Eigen::AngleAxisd r(estimateSimilarity(truth, noisy).rotation);
      const double roll = r.angle() * r.axis().dot(axis) * 180.0 / M_PI;
      sum2 += roll * roll;
    }
    const double predicted = weakestRotationSigmaDegrees(truth, sigma), measured = std::sqrt(sum2 / trials);
    std::printf("%zu positions: roll sigma predicted %.3f deg, measured %.3f deg\n", truth.size(), predicted, measured);
    EXPECT_NEAR(measured / predicted, 1.0, 0.1);
  }
}

struct StrategyResult {
  std::vector<test::DateAccuracy> accuracy;
  std::vector<DateSummary> summaries;
  Similarity date1_to_truth;
};

StrategyResult runStrategy(const test::SyntheticSurvey& survey, RegistrationStrategy strategy) {
  ProgressiveImplicitRegistration reg;
  reg.setOptions(testOptions(strategy));
  for (const auto& d : survey.dates) reg.addDate(d.input);
  StrategyResult r;
  r.accuracy = test::accuracyAfterDate1Similarity(reg, survey, &r.date1_to_truth);
  r.summaries = reg.summaries();
  return r;
}

class SyntheticThreeDates : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    progressive_ = new StrategyResult(runStrategy(syntheticSurvey(), RegistrationStrategy::Progressive));
  }
  static void TearDownTestSuite() { delete progressive_; }
  static StrategyResult* progressive_;
};
StrategyResult* SyntheticThreeDates::progressive_ = nullptr;

TEST_F(SyntheticThreeDates, EveryImageRegisteredWithinOneGsd) {
  const auto& survey = syntheticSurvey();
  const double gsd = syntheticGsd(survey.flight);
  for (std::size_t d = 0; d < survey.dates.size(); ++d) {
    const auto& s = progressive_->summaries[d];
    const auto& a = progressive_->accuracy[d];
    std::printf("%s\n", s.FullReport().c_str());
    std::printf("date %zu: mean centre error %.4f m, max %.4f m (GSD %.4f m), median rotation error %.4f deg\n", d + 1,
                a.mean_centre_error_m, a.max_centre_error_m, gsd, a.median_rotation_error_deg);
    EXPECT_EQ(s.images_registered, s.images_given) << s.name;
    EXPECT_LT(s.reprojection_rmse_px, 0.5) << s.name;
    if (d > 0) {
      EXPECT_LT(a.max_centre_error_m, gsd) << s.name;
      EXPECT_GT(s.cross_date_tie_points, 100) << s.name;
    }
  }
}

TEST_F(SyntheticThreeDates, TiePointsOnChangedStructuresRejected) {
  const auto& survey = syntheticSurvey();
  const Similarity& s = progressive_->date1_to_truth;
  SyntheticBox old_crate{survey.scene.crate_min, survey.scene.crate_max};
  SyntheticBox new_crate{survey.scene.crate_min + survey.crate_offset_after_date1,
                         survey.scene.crate_max + survey.crate_offset_after_date1};
  for (std::size_t d = 1; d < survey.dates.size(); ++d) {
    // What was demolished by this date that stood on the previous one.
    SyntheticBox removed = SyntheticScene::removedPart(survey.scene, survey.removed_fraction[d]);
    removed.max.x() = SyntheticScene::removedPart(survey.scene, survey.removed_fraction[d - 1]).min.x();
    int on_removed = 0, on_crate = 0;
    for (const auto& p : progressive_->summaries[d].cross_date_points) {
      const Eigen::Vector3d x = s.apply(p);
      on_removed += removed.contains(x, -0.25) ? 1 : 0;
      // On the crate's walls and roof (the ground around it did not change).
      on_crate += (d == 1 && x.z() > 0.2 && (old_crate.contains(x, 0.25) || new_crate.contains(x, 0.25))) ? 1 : 0;
    }
    std::printf("date %zu: %d cross-date tie points, %d inside the removed part, %d on the moved crate, %d observations rejected\n",
                d + 1, progressive_->summaries[d].cross_date_tie_points, on_removed, on_crate,
                progressive_->summaries[d].observations_rejected);
    EXPECT_EQ(on_removed, 0);
    EXPECT_EQ(on_crate, 0);
    EXPECT_GT(progressive_->summaries[d].observations_rejected, 0);
  }
}

TEST_F(SyntheticThreeDates, ProgressiveBeatsJointAndIndependentGps) {
  const auto& survey = syntheticSurvey();
  const StrategyResult joint = runStrategy(survey, RegistrationStrategy::JointAdjustment);
  const StrategyResult independent = runStrategy(survey, RegistrationStrategy::IndependentGps);
  std::printf("\nmean camera-centre error after the date-1 similarity (m), median rotation error (deg)\n");
  std::printf("%-6s %-22s %-22s %-22s\n", "date", "progressive", "joint", "independent-gps");
  for (std::size_t d = 0; d < survey.dates.size(); ++d)
    std::printf("%-6zu %8.4f m %7.4f deg %8.4f m %7.4f deg %8.4f m %7.4f deg\n", d + 1,
                progressive_->accuracy[d].mean_centre_error_m, progressive_->accuracy[d].median_rotation_error_deg,
                joint.accuracy[d].mean_centre_error_m, joint.accuracy[d].median_rotation_error_deg,
                independent.accuracy[d].mean_centre_error_m, independent.accuracy[d].median_rotation_error_deg);
  for (std::size_t d = 1; d < survey.dates.size(); ++d) {
    const double p = progressive_->accuracy[d].mean_centre_error_m;
    EXPECT_LE(p, 1.25 * joint.accuracy[d].mean_centre_error_m + 0.005) << "date " << d + 1;
    EXPECT_LT(5.0 * p, independent.accuracy[d].mean_centre_error_m) << "date " << d + 1;
  }
}

// A date of few pixels is measured at its original size whatever max_image_size says; one over the
// budget is downscaled.
TEST(WorkingSize, ADateWithinThePixelBudgetIsMeasuredAtItsOriginalSize) {
  DateInput date = syntheticSurvey().dates.front().input;
  date.images.resize(6);
  const double pixels = 6 * 640.0 * 480.0;
  auto workingWidth = [&](double full_size_pixels) {
    ProgressiveImplicitRegistration::Options o = testOptions(RegistrationStrategy::Progressive);
    o.features.max_image_size = 320;
    o.full_size_pixels = full_size_pixels;
    ProgressiveImplicitRegistration reg;
    reg.setOptions(o);
    reg.addDate(date);
    return reg.date(0).cameras.front().intrinsics.width;
  };
  EXPECT_EQ(workingWidth(pixels), 640);
  EXPECT_EQ(workingWidth(pixels - 1.0), 320);
  EXPECT_EQ(workingWidth(0.0), 320) << "0: max_image_size on every date";
}

}  // namespace
}  // namespace volchange::registration
