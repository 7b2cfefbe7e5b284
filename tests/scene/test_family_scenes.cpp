// The scene families (family_scene.h): their truth against an independent yardstick (the other date's
// points by brute force), their analytic volumes where the schedule fixes them, their controls and
// their nuisances.
#include "nearest_points.h"

#include <volchange/common/error.h>
#include <volchange/scene/family_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace volchange::scene {
namespace {

constexpr Family kAll[kFamilies] = {Family::Yard, Family::AirborneLidar, Family::Earthworks, Family::Facade};

/// A pair without the nuisances that leave a label without a neighbour to check it by (holes,
/// outliers, crowns) and without the residual, so that the points are the true positions plus noise.
Series cleanPair(Family family, std::uint32_t seed) {
  FamilyOptions o;
  o.seed = seed;
  o.hole_fraction = 0.0;
  o.outlier_fraction = 0.0;
  o.vegetation = false;
  o.registration_residual = 1e-9;
  return generateFamilyPair(family, o);
}

TEST(FamilyScenes, LabelsAgreeWithTheOtherDatesPoints) {
  for (const Family family : kAll) {
    const Series pair = cleanPair(family, 2);
    const IntervalTruth& t = pair.intervals[0];
    const double spacing = pair.options.point_spacing;
    // The other date's sampling is up to 1.5 spacings sparse (density ratio 0.5): an unchanged point has
    // one within tau plus a few of its spacings; a changed point has none within tau minus its noise.
    const double near = t.tau + 4.0 * spacing, far = t.tau - 2.0 * pair.options.noise_sigma;
    std::size_t unchanged = 0, unchanged_near = 0, changed = 0, changed_far = 0;
    for (int d = 0; d < 2; ++d) {
      const PointCloud& own = pair.dates[static_cast<std::size_t>(d)].cloud;
      const test::NearestPoints other(pair.dates[static_cast<std::size_t>(1 - d)].cloud, near);
      const auto& labels = d == 0 ? t.reference_changed : t.target_changed;
      ASSERT_EQ(labels.size(), own.size());
      for (std::size_t i = 0; i < own.size(); i += 3) {
        const double nn = other.nearest(own.global(i));
        if (labels[i]) ++changed, changed_far += nn > far;
        else ++unchanged, unchanged_near += nn <= near;
      }
    }
    const double u = double(unchanged_near) / double(unchanged), c = double(changed_far) / double(changed);
    std::printf("%s: unchanged with a neighbour %.4f (%zu), changed without %.4f (%zu)\n", familyName(family), u,
                unchanged, c, changed);
    EXPECT_GE(u, 0.97) << familyName(family);
    EXPECT_GE(c, 0.95) << familyName(family);
    EXPECT_GT(changed, 500u) << familyName(family);
  }
}

TEST(FamilyScenes, ControlsHoldNoChangeAndPairsDo) {
  for (const Family family : kAll) {
    FamilyOptions o;
    o.seed = 3;
    o.no_change = true;
    const Series control = generateFamilyPair(family, o);
    const IntervalTruth& t = control.intervals[0];
    std::size_t labelled = 0;
    for (auto l : t.reference_changed) labelled += l;
    for (auto l : t.target_changed) labelled += l;
    EXPECT_EQ(labelled, 0u) << familyName(family);
    EXPECT_EQ(t.removed_m3, 0.0);
    EXPECT_EQ(t.added_m3, 0.0);
    // Surveyed again: new sampling and residual, not the same points.
    EXPECT_NE(control.dates[0].cloud.points[0], control.dates[1].cloud.points[0]);
    o.no_change = false;
    const Series change = generateFamilyPair(family, o);
    EXPECT_GT(change.intervals[0].removed_m3 + change.intervals[0].added_m3, 1.0) << familyName(family);
    // The site is the seed's: the first date is the control's first date.
    ASSERT_EQ(change.dates[0].cloud.size(), control.dates[0].cloud.size()) << familyName(family);
    EXPECT_EQ(change.dates[0].cloud.points[100], control.dates[0].cloud.points[100]);
  }
}

TEST(FamilyScenes, NuisancesAreThoseOfRealSurveys) {
  for (const Family family : kAll) {
    for (const std::uint32_t seed : {1u, 2u}) {
      FamilyOptions o;
      o.seed = seed;
      const Series pair = generateFamilyPair(family, o);
      const PointCloud& a = pair.dates[0].cloud;
      const PointCloud& b = pair.dates[1].cloud;
      // UTM-sized coordinates, kept in double by the shift.
      EXPECT_GT(a.shift.x(), 1e5);
      EXPECT_NEAR((a.global(0) - a.shift).norm(), a.points[0].cast<double>().norm(), 1e-3);
      // Densities x0.5 to x2 between the dates (holes and visibility move the counts a little).
      const double ratio = double(b.size()) / double(a.size());
      EXPECT_GT(ratio, 0.4) << familyName(family);
      EXPECT_LT(ratio, 2.5) << familyName(family);
      // Outliers 0.5-1% of the points; a residual of 1-3 cm with a rotation.
      std::size_t outliers = 0;
      for (auto c : pair.dates[1].point_class) outliers += c == static_cast<std::uint8_t>(PointClass::Outlier);
      EXPECT_GT(double(outliers) / double(b.size()), 0.005);
      EXPECT_LT(double(outliers) / double(b.size()), 0.01);
      const Eigen::Matrix4d& e = pair.dates[1].registration_error;
      const double residual = e.block(0, 3, 3, 1).norm();
      EXPECT_GE(residual, 0.01 - 1e-9);
      EXPECT_LE(residual, 0.03 + 1e-9);
      EXPECT_FALSE(e.block(0, 0, 3, 3).isIdentity(1e-9));
    }
  }
}

TEST(FamilyScenes, FacadeVolumesAreTheSchedulesBoxes) {
  // A storey (12 x 3 m, 3.3 m deep), one or two balconies (3 x 1.1 x 1.2 m) and one to three bricked
  // openings (1.2 x 1.5 x 0.3 m): the added volume is one of those sums, nothing removed.
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    FamilyOptions o;
    o.seed = seed;
    const Series pair = generateFamilyPair(Family::Facade, o);
    bool matches = false;
    for (int balconies = 1; balconies <= 2; ++balconies)
      for (int openings = 1; openings <= 3; ++openings)
        matches = matches || std::abs(pair.intervals[0].added_m3 - (118.8 + 3.96 * balconies + 0.54 * openings)) < 1e-6;
    EXPECT_TRUE(matches) << "seed " << seed << ": added " << pair.intervals[0].added_m3;
    EXPECT_EQ(pair.intervals[0].removed_m3, 0.0);
    // Stood up: the facade is vertical, 9 m and more high.
    Eigen::Vector3f lo = pair.dates[1].cloud.points[0], hi = lo;
    for (const auto& p : pair.dates[1].cloud.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    EXPECT_GT(hi.z() - lo.z(), 12.0f);
  }
}

TEST(FamilyScenes, OptionsAreChecked) {
  FamilyOptions o;
  o.density_ratio = 50.0;
  EXPECT_THROW(generateFamilyPair(Family::Yard, o), Error);
  EXPECT_THROW(familyFromName("quarry"), Error);
  EXPECT_EQ(familyFromName("airborne_lidar"), Family::AirborneLidar);
}

}  // namespace
}  // namespace volchange::scene
