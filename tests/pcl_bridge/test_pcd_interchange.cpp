// volchange reads and writes PCD without PCL: PCL's own reader and writer are the reference here, in
// each of PCD's three data encodings.

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>

#include "test_support.h"

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace volchange;

namespace {

pcl::PointCloud<pcl::PointXYZRGBNormal> pclCloud(std::size_t n) {
  pcl::PointCloud<pcl::PointXYZRGBNormal> c;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZRGBNormal p;
    p.x = 0.37f * i;
    p.y = std::sin(0.1f * i) * 20.0f;
    p.z = -3.25f + 0.001f * i;
    p.r = static_cast<std::uint8_t>(i % 256);
    p.g = static_cast<std::uint8_t>((7 * i) % 256);
    p.b = static_cast<std::uint8_t>((13 * i + 5) % 256);
    p.normal_x = 0.0f;
    p.normal_y = 0.6f;
    p.normal_z = 0.8f;
    p.curvature = 0.01f * (i % 17);
    c.push_back(p);
  }
  return c;
}

}  // namespace

TEST(PcdInterchange, PclsAsciiBinaryAndCompressedFilesReadBackTheSamePoints) {
  test::TempDir dir;
  const auto original = pclCloud(2000);
  for (const char* encoding : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = dir.file(std::string(encoding) + ".pcd");
    pcl::PCDWriter writer;
    if (std::string(encoding) == "ascii") writer.writeASCII(path, original, 9);
    else if (std::string(encoding) == "binary") writer.writeBinary(path, original);
    else writer.writeBinaryCompressed(path, original);
    const PointCloud c = readCloud(path);
    ASSERT_EQ(c.size(), original.size()) << encoding;
    const ScalarField* red = c.field("red");
    const ScalarField* blue = c.field("blue");
    const ScalarField* curvature = c.field("curvature");
    ASSERT_TRUE(red && blue && curvature) << encoding;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d g = c.global(i);
      ASSERT_NEAR(g.x(), original[i].x, 1e-6) << encoding << " point " << i;
      ASSERT_NEAR(g.y(), original[i].y, 1e-6) << encoding << " point " << i;
      ASSERT_NEAR(g.z(), original[i].z, 1e-6) << encoding << " point " << i;
      ASSERT_EQ(red->values[i], original[i].r) << encoding << " point " << i;
      ASSERT_EQ(blue->values[i], original[i].b) << encoding << " point " << i;
      ASSERT_FLOAT_EQ(static_cast<float>(curvature->values[i]), original[i].curvature) << encoding;
    }
  }
}

TEST(PcdInterchange, PclLoadsWhatVolchangeWrites) {
  test::TempDir dir;
  const auto original = pclCloud(500);
  pcl::PCDWriter().writeBinaryCompressed(dir.file("in.pcd"), original);
  writeCloud(dir.file("out.pcd"), readCloud(dir.file("in.pcd")));
  pcl::PointCloud<pcl::PointXYZRGBNormal> back;
  ASSERT_EQ(pcl::io::loadPCDFile(dir.file("out.pcd"), back), 0);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_EQ(back[i].getVector3fMap(), original[i].getVector3fMap()) << i;
    ASSERT_EQ(back[i].rgba & 0xffffffu, original[i].rgba & 0xffffffu) << i;
    ASSERT_EQ(back[i].normal_z, original[i].normal_z) << i;
    ASSERT_EQ(back[i].curvature, original[i].curvature) << i;
  }
}

TEST(PcdInterchange, CorruptCompressedDataIsAFileError) {
  test::TempDir dir;
  const std::string path = dir.file("c.pcd");
  pcl::PCDWriter().writeBinaryCompressed(path, pclCloud(300));
  std::string bytes = test::readText(path);
  const std::size_t data = bytes.find("DATA binary_compressed\n") + 23 + 8;
  for (std::size_t k = data + 10; k < bytes.size(); k += 7) bytes[k] = static_cast<char>(0xff);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_THROW(readCloud(path), FileError);
}
