// PLY -> LAS -> PLY of a large UTM-sized cloud: the formats meet through writeCloud/readCloud.

#include <volchange/common/cloud_io.h>

#include "test_cloud_io_support.h"
#include "test_support.h"

using namespace volchange;
using volchange::test::TempDir;

TEST(CloudIoRoundTrip, HalfAMillionUtmPointsThroughPlyLasPlyKeepEveryCoordinateWithinAMillimetre) {
  TempDir dir;
  PointCloud original = test::makeSurveyCloud(500000, true);
  original.source.double_coordinates = true;
  writeCloud(dir.file("a.ply"), original);
  const PointCloud ply = readCloud(dir.file("a.ply"));
  writeCloud(dir.file("b.las"), ply);
  const PointCloud las = readCloud(dir.file("b.las"));
  EXPECT_EQ(las.source.format, "las");
  writeCloud(dir.file("c.ply"), las);
  const PointCloud back = readCloud(dir.file("c.ply"));

  ASSERT_EQ(back.size(), original.size());
  const double worst = test::maxGlobalError(original, back);
  std::printf("[ measured ] PLY -> LAS -> PLY, 500,000 UTM points: largest coordinate error %.6f m\n", worst);
  EXPECT_LT(worst, 1e-3);
  // The fields LAS has a place for come back with their values.
  ASSERT_NE(back.field("intensity"), nullptr);
  EXPECT_EQ(back.field("intensity")->values, original.field("intensity")->values);
  ASSERT_NE(back.field("classification"), nullptr);
  EXPECT_EQ(back.field("classification")->values, original.field("classification")->values);
}
