#include <volchange/common/atomic_file.h>
#include <volchange/common/coordinate_shift.h>
#include <volchange/common/error.h>
#include <volchange/common/point_cloud.h>

#include "test_support.h"

#include <filesystem>
#include <fstream>

using namespace volchange;

TEST(ShiftPolicy, AutoShiftsUtmSizedCoordinatesToRoundNumbers) {
  const Eigen::Vector3d s = ShiftPolicy::automatic().shiftFor({512345.678, 5412345.123, 234.5});
  EXPECT_DOUBLE_EQ(s.x(), 512300.0);
  EXPECT_DOUBLE_EQ(s.y(), 5412300.0);
  EXPECT_DOUBLE_EQ(s.z(), 200.0);
  EXPECT_TRUE(ShiftPolicy::automatic().shiftFor({12.0, -40.0, 3.0}).isZero());
}

TEST(ShiftPolicy, ParsesTheThreeFormsAndRefusesOthers) {
  EXPECT_EQ(ShiftPolicy::parse("auto").mode, ShiftPolicy::Mode::Auto);
  EXPECT_EQ(ShiftPolicy::parse("none").mode, ShiftPolicy::Mode::None);
  const ShiftPolicy p = ShiftPolicy::parse("500000,5400000,-12.5");
  EXPECT_EQ(p.mode, ShiftPolicy::Mode::Explicit);
  EXPECT_DOUBLE_EQ(p.value.z(), -12.5);
  EXPECT_THROW(ShiftPolicy::parse("500000,5400000"), Error);
  EXPECT_THROW(ShiftPolicy::parse("1,2,3,4"), Error);
  EXPECT_THROW(ShiftPolicy::parse("a,b,c"), Error);
}

TEST(PointCloud, ReShiftingKeepsGlobalCoordinatesToTheMillimetre) {
  PointCloud c;
  c.shift = {512300.0, 5412300.0, 200.0};
  c.points = {{45.678f, 45.123f, 34.5f}, {-120.25f, 300.5f, -10.0f}};
  const Eigen::Vector3d g0 = c.global(0), g1 = c.global(1);
  c.setShift({512000.0, 5412000.0, 0.0});
  EXPECT_LT((c.global(0) - g0).norm(), 1e-3);
  EXPECT_LT((c.global(1) - g1).norm(), 1e-3);
  const Bounds b = c.bounds();
  EXPECT_NEAR(b.min.x(), g1.x(), 1e-3);
  EXPECT_NEAR(b.max.y(), g1.y(), 1e-3);
}

TEST(PointCloud, SubsetKeepsFieldsInStep) {
  PointCloud c;
  c.points = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  ScalarField& f = c.addField("intensity", FieldType::UInt16);
  f.values = {10, 11, 12};
  const PointCloud s = c.subset({2, 0});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FLOAT_EQ(s.points[0].x(), 2.0f);
  EXPECT_DOUBLE_EQ(s.field("intensity")->values[0], 12.0);
  EXPECT_DOUBLE_EQ(s.field("intensity")->values[1], 10.0);
  EXPECT_THROW(c.subset({3}), Error);
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  test::TempDir dir;
  const std::string path = dir.file("out.txt");
  writeFileAtomically(path, [](std::ostream& o) { o << "first"; });
  EXPECT_EQ(test::readText(path), "first");
  EXPECT_THROW(writeFileAtomically(path, [](std::ostream& o) {
                 o << "half";
                 throw Error("failure in the middle");
               }),
               Error);
  EXPECT_EQ(test::readText(path), "first");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}
