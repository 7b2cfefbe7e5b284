// Determinism, analytic volumes, holes, the UTM shift, the misregistration and the pair generator.
#include <volchange/common/error.h>
#include <volchange/scene/demolition_scene.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>

namespace volchange::scene {
namespace {

SceneOptions small() {
  SceneOptions o;
  o.scale = 0.5;
  o.point_spacing = 0.2;
  return o;
}

bool sameCloud(const PointCloud& a, const PointCloud& b) {
  return a.shift == b.shift && a.size() == b.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.size() * sizeof(Eigen::Vector3f)) == 0;
}

TEST(SceneGeneration, SameSeedSameBits) {
  const Series a = generateDemolitionSeries(small()), b = generateDemolitionSeries(small());
  ASSERT_EQ(a.dates.size(), 4u);
  ASSERT_EQ(a.intervals.size(), 3u);
  for (std::size_t i = 0; i < a.dates.size(); ++i) {
    EXPECT_EQ(a.dates[i].date, b.dates[i].date);
    EXPECT_TRUE(sameCloud(a.dates[i].cloud, b.dates[i].cloud)) << "date " << i;
    EXPECT_EQ(a.dates[i].point_class, b.dates[i].point_class);
  }
  for (std::size_t i = 0; i < a.intervals.size(); ++i) {
    EXPECT_EQ(a.intervals[i].reference_changed, b.intervals[i].reference_changed);
    EXPECT_EQ(a.intervals[i].target_changed, b.intervals[i].target_changed);
  }
  SceneOptions other = small();
  other.seed = 2;
  EXPECT_FALSE(sameCloud(a.dates[0].cloud, generateDemolitionSeries(other).dates[0].cloud));
}

TEST(SceneGeneration, DatesAndDaysAreTheSchedule) {
  const Series s = generateDemolitionSeries(small());
  EXPECT_EQ(s.dates[0].date, "2021-03-02");
  EXPECT_EQ(s.dates[1].date, "2021-03-16");
  EXPECT_EQ(s.dates[2].date, "2021-03-25");
  EXPECT_EQ(s.dates[3].date, "2021-04-17");
  EXPECT_EQ(s.intervals[0].days, 14);
  EXPECT_EQ(s.intervals[1].days, 9);
  EXPECT_EQ(s.intervals[2].days, 23);
}

// The volumes worked out by hand from the schedule in sample_data/README.md (scale 1, metres).
double frustum(double base_r, double top_r, double h) {
  return M_PI * h / 3.0 * (base_r * base_r + base_r * top_r + top_r * top_r);
}

TEST(SceneGeneration, VolumesAreTheRemovedBoxesAndHeaps) {
  const double storey_a = 12.0 * 12.0 * 3.0;  // A1 or A2: 12 x 12 m, 3 m high
  const double storey_b = 10.0 * 10.0 * 3.0;
  const double parapet = 2.0 * 12.0 * 0.25 * 1.0 + 11.5 * 0.25 * 1.0;
  const double housing = 3.0 * 3.0 * 2.5;
  const double container = 6.0 * 2.44 * 2.59;
  const double heap_big = frustum(5.0, 1.0, 3.0), heap_small = frustum(3.5, 3.5 - 1.8 / 0.75, 1.8);
  const double heap_2 = frustum(4.0, 0.6, 2.4);
  const double removed[5] = {storey_a + parapet, 2.0 * storey_a + 5.0 * storey_b,
                             4.0 * storey_a + housing + 2.0 * storey_a + heap_big - heap_small, storey_a,
                             container + heap_small};
  const double added[5] = {container, heap_big, 0.0, heap_2, 0.0};
  for (const double scale : {1.0, 0.5}) {
    SceneOptions o;
    o.scale = scale;
    o.point_spacing = 0.5 * scale;
    o.dates = kMaxDates;
    const Series s = generateDemolitionSeries(o);
    ASSERT_EQ(s.intervals.size(), 5u);
    const double k = scale * scale * scale;
    for (int i = 0; i < 5; ++i) {
      EXPECT_NEAR(s.intervals[i].removed_m3, removed[i] * k, 1e-9 * removed[i]) << "interval " << i;
      EXPECT_NEAR(s.intervals[i].added_m3, added[i] * k, 1e-9 * (added[i] + 1.0)) << "interval " << i;
    }
  }
  EXPECT_NEAR(removed[1], 2364.0, 1e-9);  // what the committed sample's truth.json says
}

TEST(SceneGeneration, CoordinatesAreGlobalAroundTheOriginWithARoundShift) {
  SceneOptions o = small();
  o.origin = Eigen::Vector3d(512345.678, 5403210.123, 87.4);
  const Series s = generateDemolitionSeries(o);
  for (const SurveyDate& d : s.dates) {
    EXPECT_EQ(d.cloud.shift, Eigen::Vector3d(512346.0, 5403210.0, 87.0));
    const Bounds b = d.cloud.bounds();
    EXPECT_LT((b.min.head<2>() - o.origin.head<2>()).norm(), 40.0);
    EXPECT_LT((b.max.head<2>() - o.origin.head<2>()).norm(), 40.0);
    EXPECT_GT(b.max.x() - b.min.x(), 35.0);  // 80 m x 70 m at scale 0.5
    EXPECT_NEAR(b.min.z(), o.origin.z(), 3.0);
    for (const auto& p : d.cloud.points) ASSERT_LT(p.norm(), 100.0f) << "a local coordinate lost the shift";
  }
}

TEST(SceneGeneration, HolesRemovePointsAndChangeNoLabel) {
  SceneOptions with = small();
  with.outlier_fraction = 0.0;
  with.hole_fraction = 0.08;
  SceneOptions without = with;
  without.hole_fraction = 0.0;
  const Series h = generateDemolitionSeries(with), f = generateDemolitionSeries(without);
  for (std::size_t d = 0; d < h.dates.size(); ++d) {
    // Every point of the holed cloud is the next equal point of the full one: a subsequence.
    const auto& hp = h.dates[d].cloud.points;
    const auto& fp = f.dates[d].cloud.points;
    std::vector<std::size_t> match;
    std::size_t j = 0;
    for (const auto& p : hp) {
      while (j < fp.size() && fp[j] != p) ++j;
      ASSERT_LT(j, fp.size()) << "date " << d << ": a point that the hole-free cloud does not have";
      match.push_back(j++);
    }
    const double missing = 1.0 - double(hp.size()) / double(fp.size());
    EXPECT_GT(missing, 0.03) << "date " << d;
    EXPECT_LT(missing, 0.16) << "date " << d;
    // Labels of the surviving points are those of the hole-free series: missing data changed nothing.
    for (std::size_t i = 0; i < match.size(); ++i) {
      if (d + 1 < h.dates.size()) {
        ASSERT_EQ(h.intervals[d].reference_changed[i], f.intervals[d].reference_changed[match[i]]);
      }
      if (d > 0) {
        ASSERT_EQ(h.intervals[d - 1].target_changed[i], f.intervals[d - 1].target_changed[match[i]]);
      }
    }
  }
}

TEST(SceneGeneration, MisregistrationIsTheResidual) {
  SceneOptions o = small();
  o.registration_residual = 0.04;
  const Series s = generateDemolitionSeries(o);
  EXPECT_TRUE(s.dates[0].registration_error.isIdentity());
  for (std::size_t d = 1; d < s.dates.size(); ++d) {
    const Eigen::Matrix4d& m = s.dates[d].registration_error;
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    const Eigen::Vector3d t = m.topRightCorner<3, 1>();
    EXPECT_NEAR(t.norm(), 0.04, 1e-12);
    EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    const double angle = Eigen::AngleAxisd(r).angle();
    EXPECT_GT(angle, 0.0);
    EXPECT_LT(angle * 50.0, 0.04);  // the rotation moves the site's far corner less than the translation
  }
  o.registration_residual = 0.0;
  EXPECT_TRUE(generateDemolitionSeries(o).dates[2].registration_error.isIdentity());
}

TEST(SceneGeneration, PairHasTheRequestedSize) {
  SceneOptions o;
  o.scale = 0.5;
  for (const std::size_t n : {50000u, 200000u}) {
    const Series p = generateDemolitionPair(o, n);
    ASSERT_EQ(p.dates.size(), 2u);
    ASSERT_EQ(p.intervals.size(), 1u);
    EXPECT_EQ(p.dates[0].date, "2021-03-16");
    EXPECT_NEAR(double(p.dates[0].cloud.size()), double(n), 0.05 * n);
    EXPECT_EQ(p.intervals[0].reference_changed.size(), p.dates[0].cloud.size());
    EXPECT_EQ(p.intervals[0].target_changed.size(), p.dates[1].cloud.size());
    const double removed = (2.0 * 432.0 + 5.0 * 300.0) * 0.125;
    EXPECT_NEAR(p.intervals[0].removed_m3, removed, 1e-9);
  }
}

TEST(SceneGeneration, FacadesAreSparserThanRoofs) {
  SceneOptions o = small();
  o.hole_fraction = 0.0;
  o.outlier_fraction = 0.0;
  o.vegetation = false;
  o.dates = 2;
  // The neighbour (x 12..17, y -13..-7, top 3.75 m at scale 0.5) is never hidden except below the
  // ground, which stays under 0.6 m there: compare its roof with its north facade, edges left out.
  const Series s = generateDemolitionSeries(o);
  const PointCloud& c = s.dates[0].cloud;
  std::size_t roof = 0, facade = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (s.dates[0].point_class[i] != static_cast<std::uint8_t>(PointClass::NeighbourBuilding)) continue;
    const Eigen::Vector3d p = c.global(i) - o.origin;
    if (p.x() < 12.1 || p.x() > 16.9) continue;
    if (std::abs(p.z() - 3.75) < 0.1 && p.y() > -12.9 && p.y() < -7.1) ++roof;            // 4.8 x 5.8 m
    else if (std::abs(p.y() + 7.0) < 0.1 && p.z() > 0.6 && p.z() < 3.6) ++facade;  // north wall, 4.8 x 3 m
  }
  const double roof_density = roof / (4.8 * 5.8), facade_density = facade / (4.8 * 3.0);
  EXPECT_NEAR(facade_density / roof_density, o.facade_density, 0.1);
}

TEST(SceneGeneration, ReportsProgressAndCancels) {
  SceneOptions o = small();
  o.dates = 2;
  std::vector<std::pair<std::string, double>> calls;
  o.progress = [&](const std::string& stage, double f) {
    calls.emplace_back(stage, f);
    return true;
  };
  generateDemolitionSeries(o);
  ASSERT_GE(calls.size(), 10u);
  EXPECT_EQ(calls.front().first, "scene: date 1 of 2");
  EXPECT_EQ(calls.back(), std::make_pair(std::string("scene: date 2 of 2"), 1.0));
  for (std::size_t i = 1; i < calls.size(); ++i) {
    if (calls[i].first == calls[i - 1].first) {
      EXPECT_GE(calls[i].second, calls[i - 1].second);
    }
  }
  o.progress = [](const std::string&, double f) { return f < 0.5; };
  EXPECT_THROW(generateDemolitionSeries(o), Cancelled);
}

TEST(SceneGeneration, BadOptionsAreRefused) {
  SceneOptions o;
  o.dates = 1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("dates"), std::string::npos);
  EXPECT_THROW(generateDemolitionSeries(o), Error);
  o = {};
  o.first_date = "2021-02-30";
  EXPECT_THROW(generateDemolitionSeries(o), Error);
  o = {};
  o.point_spacing = 0.0;
  EXPECT_THROW(generateDemolitionSeries(o), Error);
  EXPECT_THROW(generateDemolitionPair(SceneOptions{}, 100000, 7), Error);
}

}  // namespace
}  // namespace volchange::scene
