// The accuracy report against an independent brute-force computation, and against residuals injected
// on purpose.

#include "synthetic_site.h"

#include <volchange/common/error.h>
#include <volchange/registration/point_to_plane_accuracy.h>

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <algorithm>
#include <numeric>
#include <random>

namespace reg = volchange::registration;
using volchange::PointCloud;
using volchange::test::displacement;
using volchange::test::makeSite;
using volchange::test::SiteOptions;

namespace {

/// Every reference point sorted by distance, the plane by SVD of the N closest: nothing shared with the
/// library's kd-tree and eigen-solver path. The sign is left out (the library orients its normals).
double bruteForceDistance(const PointCloud& ref, const Eigen::Vector3d& q_global, int n) {
  std::vector<std::pair<double, std::size_t>> d;
  for (std::size_t i = 0; i < ref.size(); ++i) d.push_back({(ref.global(i) - q_global).squaredNorm(), i});
  std::partial_sort(d.begin(), d.begin() + n, d.end());
  Eigen::MatrixXd m(n, 3);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) c += ref.global(d[k].second);
  c /= n;
  for (int k = 0; k < n; ++k) m.row(k) = (ref.global(d[k].second) - c).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinV);
  return std::abs(svd.matrixV().col(2).dot(q_global - c));
}

SiteOptions smallSite() {
  SiteOptions o;
  o.size = 40.0;
  o.spacing = 0.4;
  return o;
}

}  // namespace

TEST(PointToPlaneAccuracy, AgreesWithABruteForcePlaneFitToAMillimetre) {
  SiteOptions o = smallSite();
  const PointCloud reference = makeSite(o).cloud;
  o.seed = 11;
  PointCloud cloud = makeSite(o).cloud;
  volchange::test::transformGlobal(cloud, displacement(o.origin, {0.02, -0.03, 0.04}, 0.05, 0.0, 0.1));
  for (const int n : {6, 12, 30}) {
    reg::PointToPlaneAccuracy acc;
    acc.options().neighbours = n;
    acc.setInputCloud(cloud);
    acc.setReferenceCloud(reference);
    const auto s = acc.compute();
    ASSERT_EQ(s.measured, cloud.size());
    double worst = 0.0;
    for (std::size_t i = 0; i < cloud.size(); i += 101) {
      const double expected = bruteForceDistance(reference, cloud.global(i), n);
      worst = std::max(worst, std::abs(std::abs(acc.distances()[i]) - expected));
    }
    EXPECT_LT(worst, 1e-3) << "neighbours " << n;
    // Statistics against a direct computation on the returned distances.
    double sum = 0.0, sq = 0.0;
    for (double d : acc.distances()) sum += d, sq += d * d;
    EXPECT_NEAR(s.signed_distance.mean, sum / double(cloud.size()), 1e-9);
    EXPECT_NEAR(s.signed_distance.rms, std::sqrt(sq / double(cloud.size())), 1e-9);
  }
}

TEST(PointToPlaneAccuracy, StatisticsOfKnownValues) {
  const auto s = reg::DistanceStatistics::of({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21});
  EXPECT_DOUBLE_EQ(s.mean, 11.0);
  EXPECT_DOUBLE_EQ(s.median, 11.0);
  EXPECT_DOUBLE_EQ(s.p95, 20.0);
  EXPECT_NEAR(s.std, std::sqrt(38.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 21.0);
}

TEST(PointToPlaneAccuracy, ReproducesAnInjectedRegistrationResidual) {
  // Two independent surveys of the same unchanged site, the second 5 cm too high and 3 cm east.
  SiteOptions o;
  const PointCloud reference = makeSite(o).cloud;
  o.seed = 21;
  PointCloud cloud = makeSite(o).cloud;
  const Eigen::Vector3d injected(0.03, 0.0, 0.05);
  volchange::test::transformGlobal(cloud, displacement(o.origin, injected, 0, 0, 0));

  // On open ground (no walls, away from buildings): the mean is the vertical part, the spread the noise.
  reg::PointToPlaneAccuracy ground;
  ground.options().region.extend(o.origin + Eigen::Vector3d(-29, -29, -5));
  ground.options().region.extend(o.origin + Eigen::Vector3d(-25, 29, 5));
  ground.setInputCloud(cloud);
  ground.setReferenceCloud(reference);
  const auto g = ground.compute();
  EXPECT_GT(g.outside, 0u);
  EXPECT_NEAR(g.signed_distance.mean, injected.z(), 0.003) << g.FullReport();
  // Noise 2 cm on the cloud, and the 12-point reference plane's own share of 2 cm.
  EXPECT_NEAR(g.signed_distance.std, 0.02 * std::sqrt(1.0 + 1.0 / 12.0), 0.004) << g.FullReport();

  // With the offset removed, the fit recovers the injected residual and what is left is noise.
  reg::PointToPlaneAccuracy all;
  all.options().remove_offset = true;
  all.setInputCloud(cloud);
  all.setReferenceCloud(reference);
  const auto a = all.compute();
  ASSERT_TRUE(a.offset_removed);
  EXPECT_NEAR((a.offset.translation + injected).norm(), 0.0, 0.003) << a.FullReport();
  EXPECT_NEAR(a.signed_distance.mean, 0.0, 0.003) << a.FullReport();
  // Edges and corners make the tails; the bulk is noise: median |d| of N(0, 1.04 * 2 cm) is 1.4 cm.
  EXPECT_LT(a.absolute_distance.median, 0.018) << a.FullReport();
}

TEST(PointToPlaneAccuracy, RefusesBadInput) {
  SiteOptions o = smallSite();
  const PointCloud reference = makeSite(o).cloud;
  PointCloud empty;
  reg::PointToPlaneAccuracy acc;
  acc.setInputCloud(empty);
  acc.setReferenceCloud(reference);
  EXPECT_THROW(acc.compute(), volchange::Error);
  acc.setInputCloud(reference);
  acc.options().neighbours = 2;
  EXPECT_THROW(acc.compute(), volchange::Error);
  acc.options().neighbours = 12;
  acc.options().region.extend(Eigen::Vector3d(0, 0, 0));
  acc.options().region.extend(Eigen::Vector3d(1, 1, 1));  // nowhere near the site
  EXPECT_THROW(acc.compute(), volchange::Error);
}
