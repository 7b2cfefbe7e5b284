// Issue 18: on sites made of repeated structure (a garage's bay grid, parking rows, repeated windows)
// the alignment is right, or refuses naming the look-alike motions; never confidently wrong. Its standard
// deviations cover its error.

#include "repetitive_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/change_robust_alignment.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>

namespace reg = volchange::registration;
using volchange::test::makeRepetitivePair;
using volchange::test::RepetitivePair;
using volchange::test::RepetitiveSiteOptions;

namespace {

/// |error| / standard deviation, the largest over the six motions, at the result's own centre.
double errorInSigmas(const reg::AlignmentResult& r, const reg::SimilarityTransform& truth) {
  const reg::SimilarityTransform got = r.global();
  const Eigen::Vector3d c = r.origin + r.deviation_centre;
  const Eigen::AngleAxisd d(Eigen::Quaterniond(got.rotation * truth.rotation.transpose()));
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = (d.angle() * d.axis() * 180.0 / M_PI).cwiseAbs();
  const Eigen::Vector3d x = got.inverse()(c);
  e.tail<3>() = (got(x) - truth(x)).cwiseAbs();
  return e.cwiseQuotient(r.standard_deviation).maxCoeff();
}

bool nearTruth(const reg::SimilarityTransform& t, const RepetitivePair& p, double metres) {
  return (t(p.centre) - p.truth(p.centre)).norm() < metres;
}

}  // namespace

TEST(RepetitiveSite, ChangesThirtyToSixtyPercentAndIsDeterministic) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    RepetitiveSiteOptions o;
    o.seed = seed;
    const RepetitivePair p = makeRepetitivePair(o);
    EXPECT_GE(p.changed_fraction, 0.30) << p.layout;
    EXPECT_LE(p.changed_fraction, 0.60) << p.layout;
    EXPECT_EQ(p.reference.size(), p.reference_changed.size());
    EXPECT_EQ(p.target.size(), p.target_changed.size());
    EXPECT_LE((p.truth.inverse()(p.centre) - p.centre).norm(), o.max_offset + 1e-9) << p.layout;
    EXPECT_EQ(makeRepetitivePair(o).target.points, p.target.points);
  }
}

// Seeds drawn for the test, not tuned on (the bench measures 50+).
TEST(RepetitiveSiteAlignment, AlignedWithinTwoCentimetresOrRefusedNamingTheTruth) {
  for (std::uint32_t seed : {101u, 102u, 103u}) {
    RepetitiveSiteOptions o;
    o.seed = seed;
    const RepetitivePair p = makeRepetitivePair(o);
    try {
      const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target);
      const auto e = volchange::test::compare(r.global(), p.truth, p.centre);
      EXPECT_LT(e.translation, 0.02) << p.layout << "\n" << r.FullReport();
      EXPECT_LT(e.rotation_degrees, 0.01) << p.layout << "\n" << r.FullReport();
      EXPECT_LE(errorInSigmas(r, p.truth), 3.0) << p.layout << "\n" << r.FullReport();
      // Honest, not vacuous: the deviations stay well under the accuracy the issue asks for.
      EXPECT_LT(r.standard_deviation.tail<3>().maxCoeff(), 0.007) << r.FullReport();
      EXPECT_GE(r.precision_parts, 4) << r.FullReport();
    } catch (const reg::AmbiguousAlignment& e) {
      ASSERT_EQ(e.candidates().size(), 2u);
      EXPECT_TRUE(nearTruth(e.candidates()[0].global, p, 0.05) || nearTruth(e.candidates()[1].global, p, 0.05))
          << p.layout << "\n" << e.what();
    }
  }
}

/// The second date covers only the middle of the garage: every shift by one bay fits as well.
class MiddleOfTheGrid : public ::testing::Test {
 protected:
  static RepetitivePair make(const Eigen::Vector3d& offset) {
    RepetitiveSiteOptions o;
    o.seed = 11;
    o.changes = false;
    o.target_window = 10.0;
    o.max_offset = 0.0;
    o.max_rotation = 0.0;
    RepetitivePair p = makeRepetitivePair(o);
    const reg::SimilarityTransform off = volchange::test::displacement(p.column, offset, 0.3, -0.2, 1.0);
    volchange::test::transformGlobal(p.target, off);
    p.truth = off.inverse();
    p.centre = p.column;
    return p;
  }
};

TEST_F(MiddleOfTheGrid, RefusesNamingTwoMotionsOneBayApart) {
  const RepetitivePair p = make({3.0, -2.0, 0.5});
  try {
    const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target);
    FAIL() << "accepted an ambiguous alignment: " << r.FullReport();
  } catch (const reg::AmbiguousAlignment& e) {
    ASSERT_EQ(e.candidates().size(), 2u);
    const auto& a = e.candidates()[0].global;
    const auto& b = e.candidates()[1].global;
    // The look-alikes differ by a whole number of bays, and the message says what would decide.
    const Eigen::Vector3d shift = a(p.column) - b(p.column);
    EXPECT_NEAR(std::fmod(std::abs(shift.x()) + 8.0, 16.0), 8.0, 0.3) << e.what();
    EXPECT_NEAR(std::fmod(std::abs(shift.y()) + 8.0, 16.0), 8.0, 0.3) << e.what();
    EXPECT_GT(shift.head<2>().norm(), 15.0) << e.what();
    EXPECT_NE(std::string(e.what()).find("--prefer-small-motion"), std::string::npos) << e.what();
  }
}

TEST_F(MiddleOfTheGrid, APriorDecides) {
  const RepetitivePair p = make({3.0, -2.0, 0.5});
  reg::AlignmentOptions small;
  small.prefer_small_motion = true;
  const reg::AlignmentResult a = reg::alignToReference(p.reference, p.target, small);
  EXPECT_EQ(a.decided_by, "prefer-small-motion");
  EXPECT_TRUE(nearTruth(a.global(), p, 0.02)) << a.FullReport();

  // A known transform 1 m and 0.5 degrees off, and the truth 11 m away: the nearer look-alike is right.
  const RepetitivePair q = make({11.0, 0.0, 0.5});
  reg::AlignmentOptions prior;
  prior.initial = volchange::test::displacement(q.column, {0.8, -0.6, 0.0}, 0.0, 0.0, 0.5) * q.truth;
  const reg::AlignmentResult b = reg::alignToReference(q.reference, q.target, prior);
  EXPECT_EQ(b.decided_by, "initial");
  EXPECT_TRUE(nearTruth(b.global(), q, 0.02)) << b.FullReport();
}
