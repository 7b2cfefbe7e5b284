// The labels against an independent check: the other date's points, found by brute force.
#include "nearest_points.h"

#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace volchange::scene {
namespace {

/// The cloud with its date's misregistration undone: the true positions plus noise, global.
PointCloud unregistered(const SurveyDate& d, const Eigen::Vector3d& origin) {
  PointCloud c;
  c.shift = origin;
  const Eigen::Matrix3d r = d.registration_error.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = d.registration_error.topRightCorner<3, 1>();
  for (std::size_t i = 0; i < d.cloud.size(); ++i)
    c.points.push_back((r.transpose() * (d.cloud.global(i) - origin - t)).cast<float>());
  return c;
}

struct Agreement {
  std::size_t unchanged = 0, unchanged_near = 0;  // unchanged points with a point of the other date within r_near
  std::size_t changed = 0, changed_far = 0;        // changed points with none within r_far
};

Agreement agreement(const PointCloud& from, const std::vector<std::uint8_t>& labels,
                    const std::vector<std::uint8_t>& classes, const PointCloud& other, double r_near, double r_far) {
  const test::NearestPoints nn(other, r_near);
  Agreement a;
  for (std::size_t i = 0; i < from.size(); ++i) {
    if (classes[i] == static_cast<std::uint8_t>(PointClass::Vegetation) ||
        classes[i] == static_cast<std::uint8_t>(PointClass::Outlier))
      continue;
    const double d = nn.nearest(from.global(i));
    if (labels[i]) {
      ++a.changed;
      a.changed_far += d > r_far;
    } else {
      ++a.unchanged;
      a.unchanged_near += d <= r_near;
    }
  }
  return a;
}

class SceneLabels : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SceneOptions o;
    o.seed = 11;
    o.scale = 0.6;
    o.point_spacing = 0.1;
    o.hole_fraction = 0.0;     // a hole would leave an unchanged point without neighbours
    o.outlier_fraction = 0.0;
    o.vegetation = false;
    series_ = new Series(generateDemolitionSeries(o));
  }
  static void TearDownTestSuite() { delete series_; }
  static Series* series_;
};
Series* SceneLabels::series_ = nullptr;

TEST_F(SceneLabels, AgreeWithTheOtherDatesPoints) {
  const Series& s = *series_;
  const double sigma = s.options.noise_sigma;
  for (const IntervalTruth& t : s.intervals) {
    const SurveyDate& a = s.dates[t.from];
    const SurveyDate& b = s.dates[t.to];
    const PointCloud ca = unregistered(a, s.origin), cb = unregistered(b, s.origin);
    // An unchanged point is within tau of the other date's surface, whose points scatter 3 sigma about it
    // at a density of 70-100 a square metre: one lies within tau + 6 sigma + 0.2 m but for exp(-8.8).
    const double r_near = t.tau + 6.0 * sigma + 0.2;
    // Most changed points are far from the other surface (a removed roof is 3 m above what is left).
    const double r_far = 0.25;
    for (int side = 0; side < 2; ++side) {
      const Agreement g = side == 0 ? agreement(ca, t.reference_changed, a.point_class, cb, r_near, r_far)
                                    : agreement(cb, t.target_changed, b.point_class, ca, r_near, r_far);
      const double near = double(g.unchanged_near) / g.unchanged, far = double(g.changed_far) / g.changed;
      std::printf("interval %d %s: unchanged %zu (%.5f with a neighbour within %.2f m), changed %zu (%.4f with none within %.2f m)\n",
                  t.from, side == 0 ? "reference" : "target", g.unchanged, near, r_near, g.changed, far, r_far);
      EXPECT_GT(g.changed, 1000u);
      EXPECT_GE(near, 0.999);
      EXPECT_GE(far, 0.85);
    }
  }
}

// Without noise the other date's points lie exactly on its true surface, so the labels are crisp: a
// changed point has no other-date point within tau, an unchanged one has its surface within tau (and a
// point there at 70-100 a square metre). Every interval of the schedule, misregistration undone.
TEST(SceneLabelsNoiseFree, ChangedPointsHaveNoOtherPointWithinTau) {
  SceneOptions o;
  o.seed = 5;
  o.dates = kMaxDates;
  o.scale = 0.5;
  o.point_spacing = 0.1;
  o.noise_sigma = 0.0;
  o.hole_fraction = 0.0;
  o.outlier_fraction = 0.0;
  o.vegetation = false;
  const Series s = generateDemolitionSeries(o);
  ASSERT_EQ(s.intervals.size(), 5u);
  for (const IntervalTruth& t : s.intervals) {
    const SurveyDate& a = s.dates[t.from];
    const SurveyDate& b = s.dates[t.to];
    const PointCloud ca = unregistered(a, s.origin), cb = unregistered(b, s.origin);
    const double r_near = t.tau + 0.2, r_far = t.tau - 1e-4;  // 0.1 mm: float coordinates
    for (int side = 0; side < 2; ++side) {
      const Agreement g = side == 0 ? agreement(ca, t.reference_changed, a.point_class, cb, r_near, r_far)
                                    : agreement(cb, t.target_changed, b.point_class, ca, r_near, r_far);
      std::printf("noise-free interval %d %s: unchanged %zu (%.5f within %.2f m), changed %zu (%.5f none within %.4f m)\n",
                  t.from, side == 0 ? "reference" : "target", g.unchanged, double(g.unchanged_near) / g.unchanged,
                  r_near, g.changed, double(g.changed_far) / g.changed, r_far);
      EXPECT_GT(g.changed, 300u);
      EXPECT_EQ(g.changed_far, g.changed);
      EXPECT_GE(double(g.unchanged_near) / g.unchanged, 0.9995);
    }
  }
}

// The outlier rule: changed iff inside the material removed or added in the interval. Interval 1 > 2,
// from the schedule in sample_data/README.md (scale 1): A2's storeys 3-4 and all of wing B go, heap 1
// comes. Outliers float on the air side of the surface they were seen near, so the changed ones are
// those above what was revealed (inside the removed storeys) and none can be inside the heap's cone.
TEST(SceneLabelsOutliers, ChangedIffInsideTheChangedVolume) {
  SceneOptions o;
  o.point_spacing = 0.3;
  o.dates = 3;
  o.outlier_fraction = 0.05;
  o.vegetation = false;
  const Series s = generateDemolitionSeries(o);
  auto inBox = [](const Eigen::Vector3d& p, double x0, double y0, double z0, double x1, double y1, double z1) {
    return p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1 && p.z() > z0 && p.z() < z1;
  };
  auto changedVolume = [&](const Eigen::Vector3d& p) {
    const double rho = std::hypot(p.x() - 14.0, p.y() - 12.0);
    const bool heap = p.z() > 0.0 && p.z() < 3.0 && rho < 5.0 - p.z() * 4.0 / 3.0;
    return inBox(p, -3.0, -6.0, 6.3, 9.0, 6.0, 12.3) || inBox(p, -15.0, 6.0, 0.3, -5.0, 16.0, 15.3) || heap;
  };
  const IntervalTruth& t = s.intervals[1];
  std::size_t outliers = 0, changed = 0;
  for (int side = 0; side < 2; ++side) {
    const SurveyDate& d = s.dates[side == 0 ? t.from : t.to];
    const PointCloud c = unregistered(d, s.origin);
    const auto& labels = side == 0 ? t.reference_changed : t.target_changed;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (d.point_class[i] != static_cast<std::uint8_t>(PointClass::Outlier)) continue;
      ++outliers;
      changed += labels[i];
      const Eigen::Vector3d p = c.global(i) - s.origin;
      ASSERT_EQ(labels[i] != 0, changedVolume(p)) << "outlier at " << p.transpose() << (side ? " (target)" : " (reference)");
    }
  }
  std::printf("interval 1: %zu outliers, %zu inside the changed volume\n", outliers, changed);
  EXPECT_GT(outliers, 5000u);
  EXPECT_GT(changed, 20u);
}

TEST_F(SceneLabels, VegetationIsNeverChanged) {
  SceneOptions o;
  o.scale = 0.5;
  o.point_spacing = 0.2;
  o.dates = 3;
  const Series s = generateDemolitionSeries(o);
  for (const IntervalTruth& t : s.intervals) {
    std::size_t vegetation = 0;
    for (std::size_t i = 0; i < t.reference_changed.size(); ++i) {
      if (s.dates[t.from].point_class[i] != static_cast<std::uint8_t>(PointClass::Vegetation)) continue;
      ++vegetation;
      EXPECT_EQ(t.reference_changed[i], 0) << "vegetation point " << i;
    }
    EXPECT_GT(vegetation, 500u);
  }
}

}  // namespace
}  // namespace volchange::scene
