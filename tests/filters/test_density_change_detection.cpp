// DensityChangeDetection as a PCL filter, in a pcl:: chain.

#include <volchange/filters/density_change_detection.h>

#include "synthetic_site.h"

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

using namespace volchange;

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const PointCloud& c) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const auto& p : c.points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

const Eigen::Vector3d kBoxLo(25, 25, 0), kBoxHi(29, 29, 3);
bool inBox(const pcl::PointXYZ& p, double margin) {
  return p.x > kBoxLo.x() - margin && p.x < kBoxHi.x() + margin && p.y > kBoxLo.y() - margin &&
         p.y < kBoxHi.y() + margin && p.z > kBoxLo.z() - margin && p.z < kBoxHi.z() + margin;
}

}  // namespace

TEST(DensityChangeDetection, KeepsTheAddedPointsInAPclChain) {
  // The target gains a 4 x 4 x 3 m container; the chain thins the target, finds the change, cleans it.
  test::SurfaceSampler a(31, 0.1, 0.01), b(32, 0.1, 0.01);
  test::LabelledCloud reference, target;
  test::addSite(a, reference);
  const auto under = [](const Eigen::Vector3d& p) {
    return p.x() > kBoxLo.x() && p.x() < kBoxHi.x() && p.y() > kBoxLo.y() && p.y() < kBoxHi.y();
  };
  test::addSite(b, target, under);
  b.box(target, kBoxLo, kBoxHi, 1);

  pcl::PointCloud<pcl::PointXYZ>::Ptr thinned(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setInputCloud(toPcl(target.cloud));
  grid.setLeafSize(0.12f, 0.12f, 0.12f);
  grid.filter(*thinned);

  pcl::PointCloud<pcl::PointXYZ>::Ptr changed(new pcl::PointCloud<pcl::PointXYZ>);
  DensityChangeDetection<pcl::PointXYZ> detect;
  detect.setInputCloud(thinned);
  detect.setReferenceCloud(toPcl(reference.cloud));
  detect.filter(*changed);
  ASSERT_EQ(detect.getScores().size(), thinned->size());
  ASSERT_GT(changed->size(), 500u);

  pcl::PointCloud<pcl::PointXYZ> cleaned;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(changed);
  sor.setMeanK(8);
  sor.setStddevMulThresh(2.0);
  sor.filter(cleaned);
  ASSERT_GT(cleaned.size(), changed->size() / 2);
  std::size_t in_box = 0;
  for (const auto& p : cleaned) in_box += inBox(p, 0.1);
  EXPECT_GE(static_cast<double>(in_box) / cleaned.size(), 0.99);
  // The container's points: its roof and walls, about 4*4 + 4*4*3 m^2 at the thinned spacing.
  std::size_t box_points = 0;
  for (const auto& p : *thinned) box_points += inBox(p, 0.05) && p.z > 0.1;
  EXPECT_GE(static_cast<double>(cleaned.size()), 0.9 * box_points);

  // setNegative: the complement, no more, no less.
  pcl::Indices unchanged;
  detect.setNegative(true);
  detect.filter(unchanged);
  EXPECT_EQ(unchanged.size() + changed->size(), thinned->size());
  for (const auto i : unchanged) EXPECT_EQ(detect.getChanged()[static_cast<std::size_t>(i)], 0);
}

TEST(DensityChangeDetection, FindsNothingOnAStableSite) {
  // The point types are tested in tests/pcl_bridge (test_pcl_pipeline.cpp).
  test::SurfaceSampler a(33, 0.2, 0.01), b(34, 0.2, 0.01);
  test::LabelledCloud reference, target;
  test::addSite(a, reference);
  test::addSite(b, target);
  auto tgt = toPcl(target.cloud);
  pcl::PointXYZ bad;
  bad.x = bad.y = bad.z = std::numeric_limits<float>::quiet_NaN();
  tgt->push_back(bad);  // ignored, never changed
  DensityChangeDetection<pcl::PointXYZ> detect;
  detect.setInputCloud(tgt);
  detect.setReferenceCloud(toPcl(reference.cloud));
  pcl::PointCloud<pcl::PointXYZ> out;
  detect.filter(out);
  EXPECT_LE(out.size(), target.cloud.size() / 1000);
  EXPECT_LE(detect.getRemovedReferenceIndices().size(), reference.cloud.size() / 1000);
}
