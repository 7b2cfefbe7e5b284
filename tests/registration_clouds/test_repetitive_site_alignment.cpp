// Issue 18: on sites made of repeated structure (a garage's bay grid, parking rows, repeated windows)
// the alignment is right, or refuses naming the look-alike motions; never confidently wrong.

#include "repetitive_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/change_robust_alignment.h>
#include <volchange/registration/robust_point_to_plane_icp.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace reg = volchange::registration;
using volchange::test::makeRepetitivePair;
using volchange::test::RepetitivePair;
using volchange::test::RepetitiveSiteOptions;

namespace {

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
      // The reported deviations are never under the noise-only prediction, cover each motion's error
      // (3 of them), and stay under the accuracy the issue asks for.
      const reg::SimilarityTransform got = r.global();
      const Eigen::Vector3d c = r.deviation_centre + r.origin;
      const Eigen::AngleAxisd d(Eigen::Quaterniond(got.rotation * p.truth.rotation.transpose()));
      Eigen::Matrix<double, 6, 1> error;
      error << d.angle() * d.axis() * 180.0 / M_PI, got(c) - p.truth(c);
      for (int k = 0; k < 6; ++k) {
        EXPECT_GE(r.standard_deviation(k), 0.999 * r.fine.back().predicted_deviation(k)) << k << "\n" << r.FullReport();
        EXPECT_LE(std::abs(error(k)), 3.0 * r.standard_deviation(k)) << k << "\n" << r.FullReport();
      }
      EXPECT_LT(r.standard_deviation.tail<3>().maxCoeff(), 0.02) << r.FullReport();
      EXPECT_GE(r.precision_parts, 3) << r.FullReport();
      EXPECT_GE(r.precision_sectors, 3) << r.FullReport();
      // Refitted on more samples exactly where the rotation's deviation at the site's edge exceeds the
      // translation's and the cap allows it (AlignmentOptions::max_fine_samples), never beyond the cap.
      const reg::AlignmentOptions defaults;
      EXPECT_EQ(r.fine_samples > defaults.fine_options.target_points,
                r.rotation_lever > 1.0 && defaults.max_fine_samples > defaults.fine_options.target_points)
          << r.FullReport();
      EXPECT_LE(r.fine_samples, std::max(defaults.max_fine_samples, defaults.fine_options.target_points)) << r.FullReport();
    } catch (const reg::AmbiguousAlignment& e) {
      ASSERT_EQ(e.candidates().size(), 2u);
      EXPECT_TRUE(nearTruth(e.candidates()[0].global, p, 0.05) || nearTruth(e.candidates()[1].global, p, 0.05))
          << p.layout << "\n" << e.what();
    }
  }
}

// What the fine fit's formulation itself leaves, without search or change detector: started from the
// truth on the truly stable space, with the default planes (grown from 6 to 12 voxel centroids while they
// stay flat, see RobustPointToPlaneIcp::Options::plane_neighbours) the yaw that small faces (columns,
// slab edges, car sides) hold stays well within the 0.01 deg. Planes over a fixed 12, fitted
// across those faces' edges, left 0.0030-0.0083 deg here (mean 0.0056); over a fixed 6, 0.0011-0.0052
// (mean 0.0025).
TEST(RepetitiveSiteFineFit, FromTheTruthOnTheTrulyStableSpaceWellWithinTheBar) {
  double sum = 0.0;
  const std::uint32_t seeds[] = {101u, 102u, 103u, 104u};
  for (std::uint32_t seed : seeds) {
    RepetitiveSiteOptions o;
    o.seed = seed;
    const RepetitivePair p = makeRepetitivePair(o);
    const reg::SimilarityTransform truth = p.truth.rebased(p.target.shift, p.reference.shift);
    reg::RobustPointToPlaneIcp fine;
    fine.setReference(p.reference.points);
    const auto r = fine.align(p.target.points, truth, volchange::test::trulyChangedSpace(p));
    const auto e = volchange::test::compare(r.transform, truth, r.summary.covariance_centre);
    EXPECT_LT(e.rotation_degrees, 0.0065) << p.layout << "\n" << r.summary.FullReport();
    EXPECT_LT(e.translation, 0.01) << p.layout << "\n" << r.summary.FullReport();
    sum += e.rotation_degrees;
  }
  EXPECT_LT(sum / std::size(seeds), 0.004);
}

// A known transform (here the truth, 0.6 m and 0.3 degrees off) is searched from: without the global
// stage the alignment starts there alone, in global coordinates whatever the clouds' shifts.
TEST(RepetitiveSiteAlignment, StartsFromAGivenInitialTransform) {
  RepetitiveSiteOptions o;
  o.seed = 104;
  const RepetitivePair p = makeRepetitivePair(o);
  reg::AlignmentOptions prior;
  prior.coarse = false;
  prior.initial = volchange::test::displacement(p.centre, {0.5, -0.3, 0.1}, 0.0, 0.1, 0.3) * p.truth;
  const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target, prior);
  EXPECT_TRUE(nearTruth(r.global(), p, 0.02)) << p.layout << "\n" << r.FullReport();
  ASSERT_EQ(r.candidates.size(), 1u);
  EXPECT_EQ(r.decided_by, "agreement");
}

namespace {

// The truly ambiguous site: 15 x 2 bays of 6 m, nothing else, nothing changed, displaced by up to 2 m and
// 1 degree, so that the truth is the smallest motion and a shift by one bay (6 m) explains 14 of the 15
// strips as well.
RepetitivePair ambiguousPair() {
  RepetitiveSiteOptions o;
  o.seed = 5;
  o.periodic_bays = 15;
  o.bay = 6.0;
  o.spacing = 0.5;
  o.max_offset = 2.0;
  o.max_rotation = 1.0;
  return makeRepetitivePair(o);
}

/// Horizontal distance between where \p a and \p b put the site's centre.
double apart(const reg::SimilarityTransform& a, const reg::SimilarityTransform& b, const RepetitivePair& p) {
  return (a(p.centre) - b(p.centre)).head<2>().norm();
}

}  // namespace

TEST(AmbiguousSite, RefusedNamingBothMotionsAndTheirScores) {
  const RepetitivePair p = ambiguousPair();
  try {
    const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target);
    FAIL() << "accepted an ambiguous site: " << p.layout << "\n" << r.FullReport();
  } catch (const reg::AmbiguousAlignment& e) {
    ASSERT_EQ(e.candidates().size(), 2u) << e.what();
    const auto& c = e.candidates();
    // One is the truth, the other one bay off it, and the message names both with their scores.
    const int truth = nearTruth(c[0].global, p, 0.05) ? 0 : nearTruth(c[1].global, p, 0.05) ? 1 : -1;
    ASSERT_GE(truth, 0) << p.layout << "\n" << e.what();
    EXPECT_NEAR(apart(c[0].global, c[1].global, p), 6.0, 0.1) << e.what();
    EXPECT_GE(c[1].agreement, 0.9 * c[0].agreement) << e.what();
    const std::string m = e.what();
    EXPECT_NE(m.find("1) translation"), std::string::npos) << m;
    EXPECT_NE(m.find("2) translation"), std::string::npos) << m;
    EXPECT_NE(m.find("--prefer-small-motion"), std::string::npos) << m;
  }
}

TEST(AmbiguousSite, DecidedByPreferSmallMotion) {
  const RepetitivePair p = ambiguousPair();
  reg::AlignmentOptions o;
  o.prefer_small_motion = true;
  const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target, o);
  EXPECT_TRUE(nearTruth(r.global(), p, 0.02)) << p.layout << "\n" << r.FullReport();
  EXPECT_EQ(r.decided_by, "prefer-small-motion") << r.FullReport();
  EXPECT_GE(r.candidates.size(), 2u) << r.FullReport();
}

TEST(AmbiguousSite, DecidedByMaxOffset) {
  const RepetitivePair p = ambiguousPair();
  reg::AlignmentOptions o;
  o.max_offset = 3.5;  // the truth moves the site by at most 2 m, a bay's shift by 4 m or more
  const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target, o);
  EXPECT_TRUE(nearTruth(r.global(), p, 0.02)) << p.layout << "\n" << r.FullReport();
}

TEST(AmbiguousSite, DecidedByAnInitialTransform) {
  const RepetitivePair p = ambiguousPair();
  reg::AlignmentOptions o;
  // A previous transform a metre and 0.2 degrees off the truth: searched from, and nearest to the truth.
  o.initial = volchange::test::displacement(p.centre, {0.8, -0.5, 0.1}, 0.0, 0.05, 0.2) * p.truth;
  const reg::AlignmentResult r = reg::alignToReference(p.reference, p.target, o);
  EXPECT_TRUE(nearTruth(r.global(), p, 0.02)) << p.layout << "\n" << r.FullReport();
  EXPECT_EQ(r.decided_by, "initial") << r.FullReport();
}
