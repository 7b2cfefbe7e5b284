#include <volchange/common/error.h>
#include <volchange/registration/similarity_transform.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

using volchange::registration::SimilarityTransform;

namespace {

SimilarityTransform sample() {
  SimilarityTransform t;
  t.scale = 1.003;
  t.rotation = SimilarityTransform::rotationFromEulerDegrees(2.0, -3.5, 4.25);
  t.translation = Eigen::Vector3d(12.0, -8.5, 1.25);
  return t;
}

}  // namespace

TEST(SimilarityTransform, EulerAnglesRoundTrip) {
  const Eigen::Vector3d e = sample().eulerAnglesDegrees();
  EXPECT_NEAR(e.x(), 2.0, 1e-12);
  EXPECT_NEAR(e.y(), -3.5, 1e-12);
  EXPECT_NEAR(e.z(), 4.25, 1e-12);
  // Rz(yaw) Ry(pitch) Rx(roll): a pure yaw turns x towards y.
  const Eigen::Vector3d x = SimilarityTransform::rotationFromEulerDegrees(0, 0, 90) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR((x - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

TEST(SimilarityTransform, CompositionAndInverse) {
  const SimilarityTransform a = sample();
  SimilarityTransform b;
  b.rotation = SimilarityTransform::rotationFromEulerDegrees(-1, 0.5, 30);
  b.translation = Eigen::Vector3d(-3, 4, 5);
  const Eigen::Vector3d p(7.0, -2.0, 3.0);
  EXPECT_NEAR(((a * b)(p) - a(b(p))).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.inverse()(a(p)) - p).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.matrix() * p.homogeneous()).head<3>().x(), a(p).x(), 1e-12);
}

TEST(SimilarityTransform, RebasedKeepsUtmCoordinatesExact) {
  const SimilarityTransform a = sample();
  const Eigen::Vector3d origin(512000.0, 5403000.0, 120.0);
  const Eigen::Vector3d global = origin + Eigen::Vector3d(3.0, 4.0, 5.0);
  const SimilarityTransform local = a.rebased(origin, origin);
  EXPECT_NEAR(((local(global - origin) + origin) - a(global)).norm(), 0.0, 1e-8);
  // ... and back to global.
  const SimilarityTransform back = local.rebased(-origin, -origin);
  EXPECT_NEAR((back.translation - a.translation).norm(), 0.0, 1e-8);
}

TEST(SimilarityTransform, FromMatrixRefusesShearAndReflection) {
  const SimilarityTransform a = sample();
  const SimilarityTransform b = SimilarityTransform::fromMatrix(a.matrix());
  EXPECT_NEAR(b.scale, a.scale, 1e-12);
  EXPECT_NEAR((b.rotation - a.rotation).norm(), 0.0, 1e-12);
  Eigen::Matrix4d shear = a.matrix();
  shear(0, 1) += 0.05;
  EXPECT_THROW(SimilarityTransform::fromMatrix(shear), volchange::Error);
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(0, 0) = -1.0;
  EXPECT_THROW(SimilarityTransform::fromMatrix(mirror), volchange::Error);
}
