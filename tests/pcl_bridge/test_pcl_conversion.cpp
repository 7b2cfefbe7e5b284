#include <volchange/common/pcl_conversion.h>

#include "../common/test_cloud_io_support.h"

#include <gtest/gtest.h>

using namespace volchange;

TEST(PclBridge, PclCloudsHoldLocalCoordinatesAndTheShiftComesBackThroughFromPcl) {
  const PointCloud cloud = test::makeSurveyCloud(500, true);
  pcl::PointCloud<pcl::PointXYZI> p;
  toPcl(cloud, p);
  ASSERT_EQ(p.size(), cloud.size());
  EXPECT_EQ(p.width, cloud.size());
  EXPECT_EQ(p.height, 1u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(p[i].getVector3fMap(), cloud.points[i]);
    ASSERT_EQ(p[i].intensity, static_cast<float>(cloud.field("intensity")->values[i]));
  }
  PointCloud back;
  fromPcl(p, cloud.shift, back);
  EXPECT_EQ(back.shift, cloud.shift);
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_LT(test::maxGlobalError(cloud, back), 1e-9);
  ASSERT_NE(back.field("intensity"), nullptr);
  EXPECT_EQ(back.field("intensity")->values, cloud.field("intensity")->values);
}

TEST(PclBridge, ColourAndNormalsTravelWhenThePointTypeHasThem) {
  PointCloud cloud = test::makeSurveyCloud(300, false);
  cloud.fields.clear();
  const char* colour[] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k) {
    ScalarField& f = cloud.addField(colour[k], FieldType::UInt16);  // LAS depth: scaled to 8 bits
    for (std::size_t i = 0; i < cloud.size(); ++i) f.values[i] = 257.0 * static_cast<double>((i + 50 * k) % 256);
  }
  const char* normal[] = {"nx", "ny", "nz"};
  for (int k = 0; k < 3; ++k) {
    ScalarField& f = cloud.addField(normal[k], FieldType::Float32);
    for (std::size_t i = 0; i < cloud.size(); ++i) f.values[i] = k == 2 ? 1.0 : 0.0;
  }
  pcl::PointCloud<pcl::PointXYZRGBNormal> p;
  toPcl(cloud, p);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(p[i].r, (i + 0) % 256);
    ASSERT_EQ(p[i].g, (i + 50) % 256);
    ASSERT_EQ(p[i].b, (i + 100) % 256);
    ASSERT_EQ(p[i].normal_z, 1.0f);
  }
  PointCloud back;
  fromPcl(p, cloud.shift, back);
  for (const char* n : {"red", "green", "blue", "nx", "ny", "nz"}) ASSERT_NE(back.field(n), nullptr) << n;
  EXPECT_EQ(back.field("red")->type, FieldType::UInt8);
  EXPECT_EQ(back.field("green")->values[10], 60.0);
  EXPECT_EQ(back.field("nz")->values[7], 1.0);
  EXPECT_EQ(back.field("intensity"), nullptr) << "PointXYZRGBNormal has no intensity";

  pcl::PointCloud<pcl::PointXYZ> plain;  // fields the type cannot hold are dropped, points kept
  toPcl(cloud, plain);
  ASSERT_EQ(plain.size(), cloud.size());
  EXPECT_EQ(plain[5].getVector3fMap(), cloud.points[5]);
}
