// The whole alignment on clouds with UTM coordinates: a demolished date displaced by up to 15 m and
// 5 degrees about all three axes, with its fields and shift carried through.

#include "synthetic_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/change_robust_alignment.h>

#include <gtest/gtest.h>

namespace reg = volchange::registration;
using volchange::PointCloud;
using volchange::test::compare;
using volchange::test::displacement;
using volchange::test::makeSite;
using volchange::test::SiteOptions;

namespace {

const Eigen::Vector3d kOrigin(512000.0, 5403000.0, 120.0);

struct Case {
  PointCloud reference, target;
  reg::SimilarityTransform truth;  // target global -> reference global
};

Case displacedDemolition(const Eigen::Vector3d& offset, double roll, double pitch, double yaw, double scale = 1.0) {
  SiteOptions before, after;
  after.demolished = true;
  Case c;
  c.reference = makeSite(before).cloud;
  c.target = makeSite(after).cloud;
  const reg::SimilarityTransform off = displacement(kOrigin, offset, roll, pitch, yaw, scale);
  volchange::test::transformGlobal(c.target, off);
  c.truth = off.inverse();
  return c;
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const volchange::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ChangeRobustAlignment, MeetsTheIssueTargetsAtFifteenMetresAndFiveDegrees) {
  const Case c = displacedDemolition({11.0, -10.0, 2.0}, 5.0, -5.0, 5.0);
  const reg::AlignmentResult r = reg::alignToReference(c.reference, c.target);
  const auto e = compare(r.global(), c.truth, kOrigin);
  EXPECT_LT(e.translation, 0.02) << r.FullReport();
  EXPECT_LT(e.rotation_degrees, 0.01) << r.FullReport();
  // RMS at the noise level (2 cm on the target, the reference planes are smoother).
  EXPECT_LT(r.rms, 0.03) << r.FullReport();
  EXPECT_GT(r.rms, 0.012) << r.FullReport();
  EXPECT_GE(r.rounds, 2);
  EXPECT_GT(r.changed_fraction, 0.05) << "the change detector found nothing to leave out";
  EXPECT_EQ(r.origin, c.reference.shift);
}

TEST(ChangeRobustAlignment, SimilarityModelRecoversScale) {
  const Case c = displacedDemolition({-8.0, 6.0, -1.0}, -2.0, 3.0, -4.0, 1.004);
  reg::AlignmentOptions o;
  o.model = reg::TransformModel::Similarity;
  const reg::AlignmentResult r = reg::alignToReference(c.reference, c.target, o);
  const auto e = compare(r.global(), c.truth, kOrigin);
  EXPECT_LT(e.translation, 0.02) << r.FullReport();
  EXPECT_LT(e.rotation_degrees, 0.01) << r.FullReport();
  EXPECT_LT(e.scale, 1e-4) << r.FullReport();
}

TEST(ChangeRobustAlignment, AppliedCloudKeepsFieldsShiftAndMovesPointsInDouble) {
  Case c = displacedDemolition({3.0, 2.0, 0.5}, 1.0, 0.5, 2.0);
  auto& intensity = c.target.addField("intensity", volchange::FieldType::UInt16);
  for (std::size_t i = 0; i < c.target.size(); ++i) intensity.values[i] = double(i % 65536);
  for (const char* n : {"nx", "ny", "nz"}) c.target.addField(n, volchange::FieldType::Float32);
  c.target.field("nz")->values.assign(c.target.size(), 1.0);
  c.target.setShift(kOrigin + Eigen::Vector3d(250.0, -130.0, 0.0));  // a shift of its own

  reg::AlignmentResult r;
  r.origin = c.reference.shift;
  r.transform = c.truth.rebased(r.origin, r.origin);
  const PointCloud out = reg::applyAlignment(c.target, r);
  ASSERT_EQ(out.size(), c.target.size());
  EXPECT_EQ(out.shift, c.reference.shift);
  ASSERT_NE(out.field("intensity"), nullptr);
  EXPECT_EQ(out.field("intensity")->values, c.target.field("intensity")->values);
  for (std::size_t i = 0; i < out.size(); i += 997) {
    EXPECT_NEAR((out.global(i) - c.truth(c.target.global(i))).norm(), 0.0, 1e-4);
  }
  const Eigen::Vector3d n(out.field("nx")->values[0], out.field("ny")->values[0], out.field("nz")->values[0]);
  EXPECT_NEAR((n - c.truth.rotation * Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-6);
}

TEST(ChangeRobustAlignment, RefusesBadInputWithAClearMessage) {
  const Case c = displacedDemolition({1.0, 1.0, 0.0}, 0, 0, 1);
  PointCloud empty;
  EXPECT_NE(messageOf([&] { reg::alignToReference(c.reference, empty); }).find("empty"), std::string::npos);

  SiteOptions flat;
  flat.buildings = false;
  flat.undulation = 0.0;
  const PointCloud plane = makeSite(flat).cloud;
  flat.seed = 3;
  const PointCloud plane2 = makeSite(flat).cloud;
  EXPECT_NE(messageOf([&] { reg::alignToReference(plane, plane2); }).find("degenerate"), std::string::npos);

  PointCloud far = c.target;
  volchange::test::transformGlobal(far, displacement(kOrigin, {0.0, 900.0, 0.0}, 0, 0, 0));
  reg::AlignmentOptions bounded;
  bounded.max_offset = 20.0;
  EXPECT_NE(messageOf([&] { reg::alignToReference(c.reference, far, bounded); }).find("do not overlap"),
            std::string::npos);
  reg::AlignmentOptions fine_only;
  fine_only.coarse = false;
  EXPECT_NE(messageOf([&] { reg::alignToReference(c.reference, far, fine_only); }).find("do not overlap"),
            std::string::npos);

  PointCloud nan = c.target;
  nan.points[10].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(messageOf([&] { reg::alignToReference(c.reference, nan); }).find("non-finite"), std::string::npos);
}

// Every stage on 1, 2 and 3 threads (explicit, so that a one-core machine still compares): the same bits of
// the transform and of its standard deviations, the same rounds and iterations; it replaces the check that
// two runs on the default count agree.
TEST(ChangeRobustAlignment, SameBitsOnOneTwoAndThreeThreads) {
  const Case c = displacedDemolition({-6.0, 9.0, 1.0}, 2.0, 1.0, -3.0);
  reg::AlignmentOptions o;
  o.threads = 1;
  const auto one = reg::alignToReference(c.reference, c.target, o);
  for (int threads : {2, 3}) {
    o.threads = threads;
    const auto r = reg::alignToReference(c.reference, c.target, o);
    EXPECT_EQ(r.transform.matrix(), one.transform.matrix()) << threads << " threads";
    EXPECT_EQ(r.standard_deviation, one.standard_deviation) << threads << " threads";
    EXPECT_EQ(r.rounds, one.rounds) << threads << " threads";
    EXPECT_EQ(r.fine_iterations, one.fine_iterations) << threads << " threads";
  }
}
