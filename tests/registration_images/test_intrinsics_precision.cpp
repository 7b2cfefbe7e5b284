// The principal point and the distortion are refined only when the block determines them: the predicted
// precision (the marginal covariance) checked against the spread over repeated noise, and the significance
// rule against a decentred and a centred lens, a distorted and a distortion-free one. Tie points are projected, not rendered: the truth is exact.

#include <volchange/registration/bundle_adjustment.h>
#include <volchange/registration/intrinsics_precision.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace volchange::registration {
namespace {

constexpr double kNoisePx = 0.3;

struct SimulatedBlock {
  ImageBlock block;
  CameraIntrinsics truth;
};

// Eight images on a ring 30 m above a 40 x 40 m site, tilted 30 degrees towards its centre (a convergent
// UAV block), 800 tie points, observations with kNoisePx Gaussian noise. The adjustment starts from the
// true poses, points and k1, with the principal point at the image centre and the focal length 2% off.
SimulatedBlock simulate(const Eigen::Vector2d& principal_offset_px, unsigned seed, double k1 = -0.05) {
  SimulatedBlock s;
  s.truth = CameraIntrinsics::fromFocal(1000, 750, 900.0);
  s.truth.params[CameraIntrinsics::kCx] += principal_offset_px.x();
  s.truth.params[CameraIntrinsics::kCy] += principal_offset_px.y();
  s.truth.params[CameraIntrinsics::kK1] = k1;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> site(-20.0, 20.0), height(0.0, 6.0);
  std::normal_distribution<double> noise(0.0, kNoisePx);
  BlockCamera camera;
  camera.intrinsics = CameraIntrinsics::fromFocal(1000, 750, 900.0 * 1.02);
  camera.intrinsics.params[CameraIntrinsics::kK1] = k1;
  s.block.cameras.push_back(camera);
  for (int i = 0; i < 8; ++i) {
    const double a = 2.0 * M_PI * i / 8.0;
    const Eigen::Vector3d centre(18.0 * std::cos(a), 18.0 * std::sin(a), 30.0);
    const Eigen::Vector3d z = (Eigen::Vector3d(0.5 * centre.x(), 0.5 * centre.y(), 0.0) - centre).normalized();
    const Eigen::Vector3d x = Eigen::Vector3d(-std::sin(a + 0.4 * i), std::cos(a + 0.4 * i), 0.0).cross(z).normalized();
    Eigen::Matrix3d R;
    R.row(0) = x.transpose();
    R.row(1) = z.cross(x).transpose();
    R.row(2) = z.transpose();
    BlockImage im;
    im.pose = CameraPose::fromRotationAndCentre(R, centre);
    im.registered = true;
    im.features.width = 1000;
    im.features.height = 750;
    s.block.images.push_back(im);
  }
  for (int p = 0; p < 800; ++p) {
    TiePoint tp;
    tp.position = Eigen::Vector3d(site(rng), site(rng), height(rng));
    tp.triangulated = true;
    for (int i = 0; i < 8; ++i) {
      Eigen::Vector2d uv;
      BlockImage& im = s.block.images[i];
      if (!s.truth.project(im.pose, tp.position, &uv) || uv.x() < 0 || uv.y() < 0 || uv.x() > 999 || uv.y() > 749) continue;
      uv += Eigen::Vector2d(noise(rng), noise(rng));
      tp.observations.push_back({i, static_cast<int>(im.features.keypoints.size())});
      im.features.keypoints.push_back(uv.cast<float>());
    }
    if (tp.observations.size() >= 2) s.block.points.push_back(tp);
  }
  return s;
}

BundleAdjustmentOptions selfCalibration() {
  BundleAdjustmentOptions o;
  o.refine_intrinsics = true;
  o.refine_principal_point = true;  // this convergent ring determines it: the significance rule decides
  return o;
}

Eigen::Vector2d principalOffset(const CameraIntrinsics& c) {
  return {c.params[CameraIntrinsics::kCx] - 0.5 * (c.width - 1), c.params[CameraIntrinsics::kCy] - 0.5 * (c.height - 1)};
}

TEST(IntrinsicsPrecision, PredictsTheSpreadOfThePrincipalPoint) {
  const Eigen::Vector2d offset(12.0, -9.0);
  const std::vector<int> params = {CameraIntrinsics::kFocal, CameraIntrinsics::kCx, CameraIntrinsics::kCy,
                                   CameraIntrinsics::kK1,    CameraIntrinsics::kK2, CameraIntrinsics::kP1,
                                   CameraIntrinsics::kP2};
  const int runs = 16;
  double sum_sq_x = 0.0, sum_sq_y = 0.0, predicted_x = 0.0, predicted_y = 0.0, sigma0 = 0.0;
  for (int r = 0; r < runs; ++r) {
    SimulatedBlock s = simulate(offset, 100u + r);
    BundleAdjustmentOptions o = selfCalibration();
    o.calibration_significance = 0.0;  // every estimate kept: the spread of the free estimate is measured
    adjustBundle(s.block, o);
    const Eigen::Vector2d error = principalOffset(s.block.cameras[0].intrinsics) - offset;
    sum_sq_x += error.x() * error.x();
    sum_sq_y += error.y() * error.y();
    const IntrinsicsPrecision p = intrinsicsPrecision(s.block, params, o.loss_scale_px)[0];
    ASSERT_TRUE(p.valid);
    predicted_x += p.sigma(CameraIntrinsics::kCx) / runs;
    predicted_y += p.sigma(CameraIntrinsics::kCy) / runs;
    sigma0 += p.sigma0_px / runs;
  }
  const double measured_x = std::sqrt(sum_sq_x / runs), measured_y = std::sqrt(sum_sq_y / runs);
  std::printf("principal point sigma: predicted %.3f %.3f px, measured over %d noise draws %.3f %.3f px; sigma0 %.3f px "
              "(noise %.2f)\n",
              predicted_x, predicted_y, runs, measured_x, measured_y, sigma0, kNoisePx);
  EXPECT_NEAR(sigma0, kNoisePx, 0.1 * kNoisePx);
  // 16 draws estimate a standard deviation to about +-18%: a factor 1.6 either way is a wrong covariance.
  EXPECT_GT(measured_x / predicted_x, 1.0 / 1.6);
  EXPECT_LT(measured_x / predicted_x, 1.6);
  EXPECT_GT(measured_y / predicted_y, 1.0 / 1.6);
  EXPECT_LT(measured_y / predicted_y, 1.6);
}

TEST(IntrinsicsPrecision, DecentredLensRefinedCentredLensHeld) {
  SimulatedBlock decentred = simulate(Eigen::Vector2d(12.0, -9.0), 7u);
  const BundleAdjustmentSummary a = adjustBundle(decentred.block, selfCalibration());
  std::printf("%s", a.calibration_report.c_str());
  const Eigen::Vector2d found = principalOffset(decentred.block.cameras[0].intrinsics);
  EXPECT_LT((found - Eigen::Vector2d(12.0, -9.0)).norm(), 1.0) << found.transpose();

  SimulatedBlock centred = simulate(Eigen::Vector2d::Zero(), 7u);
  const BundleAdjustmentSummary b = adjustBundle(centred.block, selfCalibration());
  std::printf("%s", b.calibration_report.c_str());
  EXPECT_EQ(principalOffset(centred.block.cameras[0].intrinsics), Eigen::Vector2d::Zero())
      << "a shift within the noise is not kept";
  EXPECT_EQ(centred.block.cameras[0].intrinsics.params[CameraIntrinsics::kP1], 0.0);
  EXPECT_LT(centred.block.reprojectionRmse(), 1.2 * kNoisePx);
}

TEST(IntrinsicsPrecision, DistortedLensRefinedDistortionFreeLensHeld) {
  SimulatedBlock distorted = simulate(Eigen::Vector2d::Zero(), 11u, -0.05);
  std::printf("%s", adjustBundle(distorted.block, selfCalibration()).calibration_report.c_str());
  EXPECT_NEAR(distorted.block.cameras[0].intrinsics.params[CameraIntrinsics::kK1], -0.05, 0.005);

  SimulatedBlock undistorted = simulate(Eigen::Vector2d::Zero(), 11u, 0.0);
  std::printf("%s", adjustBundle(undistorted.block, selfCalibration()).calibration_report.c_str());
  EXPECT_EQ(undistorted.block.cameras[0].intrinsics.params[CameraIntrinsics::kK1], 0.0) << "k1 within the noise is not kept";
  EXPECT_EQ(undistorted.block.cameras[0].intrinsics.params[CameraIntrinsics::kK2], 0.0);
  EXPECT_LT(undistorted.block.reprojectionRmse(), 1.2 * kNoisePx);
}

}  // namespace
}  // namespace volchange::registration
