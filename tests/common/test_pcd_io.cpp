#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/pcd_io.h>

#include "test_cloud_io_support.h"
#include "test_support.h"

#include <fstream>

using namespace volchange;
using volchange::test::TempDir;

TEST(PcdRoundTrip, LocalFloatCloudKeepsPointsAndFieldTypesExactly) {
  TempDir dir;
  const PointCloud original = test::makeSurveyCloud(3000, false);
  writeCloud(dir.file("a.pcd"), original);
  EXPECT_EQ(detectFormat(dir.file("a.pcd")), CloudFormat::Pcd);
  const PointCloud back = readCloud(dir.file("a.pcd"));
  EXPECT_EQ(back.source.format, "pcd");
  EXPECT_FALSE(back.source.double_coordinates);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t i = 0; i < original.size(); ++i) ASSERT_EQ(back.points[i], original.points[i]);
  ASSERT_EQ(back.fields.size(), original.fields.size());
  for (std::size_t f = 0; f < original.fields.size(); ++f) {
    EXPECT_EQ(back.fields[f].name, original.fields[f].name);
    EXPECT_EQ(back.fields[f].type, original.fields[f].type);
    for (std::size_t i = 0; i < original.size(); ++i)
      ASSERT_EQ(back.fields[f].values[i], original.fields[f].type == FieldType::Float32
                                              ? double(float(original.fields[f].values[i]))
                                              : original.fields[f].values[i]);
  }
}

TEST(PcdRoundTrip, ShiftedUtmCloudGoesOutInDoubleAndSurvivesPcdToPlyToTheMillimetre) {
  TempDir dir;
  const PointCloud original = test::makeSurveyCloud(3000, true);
  writeCloud(dir.file("utm.pcd"), original);
  const PointCloud pcd = readCloud(dir.file("utm.pcd"));
  EXPECT_TRUE(pcd.source.double_coordinates);
  EXPECT_EQ(pcd.shift, ShiftPolicy::automatic().shiftFor(original.global(0)));
  writeCloud(dir.file("utm.ply"), pcd);
  const PointCloud ply = readCloud(dir.file("utm.ply"));
  ASSERT_EQ(ply.size(), original.size());
  EXPECT_LT(test::maxGlobalError(original, ply), 1e-3);
}

TEST(PcdRoundTrip, EightBitColourIsPackedAsPclRgbAndUnpackedBack) {
  TempDir dir;
  PointCloud c = test::makeSurveyCloud(50, false);
  c.fields.clear();
  const char* names[] = {"red", "green", "blue"};
  for (int k = 0; k < 3; ++k) {
    ScalarField& f = c.addField(names[k], FieldType::UInt8);
    for (std::size_t i = 0; i < c.size(); ++i) f.values[i] = static_cast<double>((i * (k + 3) * 37) % 256);
  }
  writeCloud(dir.file("rgb.pcd"), c);
  const std::string text = test::readText(dir.file("rgb.pcd"));
  EXPECT_NE(text.find("FIELDS x y z rgb"), std::string::npos) << text.substr(0, 200);
  const PointCloud back = readCloud(dir.file("rgb.pcd"));
  for (int k = 0; k < 3; ++k) {
    ASSERT_NE(back.field(names[k]), nullptr);
    EXPECT_EQ(back.field(names[k])->type, FieldType::UInt8);
    EXPECT_EQ(back.field(names[k])->values, c.field(names[k])->values) << names[k];
  }
}

TEST(PcdRead, OrganisedAsciiCloudSkipsNanPointsAndKeepsArrayFieldsAsNumberedColumns) {
  TempDir dir;
  const std::string path = dir.file("org.pcd");
  std::ofstream(path) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity hist\nSIZE 4 4 4 4 2\nTYPE F F F F U\n"
                         "COUNT 1 1 1 1 2\nWIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\nDATA ascii\n"
                         "1 2 3 0.5 7 8\nnan nan nan 0 0 0\n4 5 6 1.5 9 10\n-1 -2 -3 2.5 11 12\n";
  const PointCloud c = readCloud(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  ASSERT_NE(c.field("hist_1"), nullptr);
  EXPECT_EQ(c.field("hist_1")->type, FieldType::UInt16);
  EXPECT_EQ(c.field("hist_1")->values, (std::vector<double>{8, 10, 12}));
  EXPECT_EQ(c.field("intensity")->values, (std::vector<double>{0.5, 1.5, 2.5}));
  ASSERT_EQ(c.source.warnings.size(), 1u);
  EXPECT_NE(c.source.warnings[0].find("point 1"), std::string::npos) << c.source.warnings[0];
}

TEST(PcdRead, ACountTheFileCannotHoldAndAMissingHeaderAreFileErrors) {
  TempDir dir;
  const std::string path = dir.file("bad.pcd");
  std::ofstream(path) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3000000000\nHEIGHT 1\n"
                         "POINTS 3000000000\nDATA binary\n0123456789";
  try {
    readCloud(path);
    ADD_FAILURE() << "no error";
  } catch (const FileError& e) {
    EXPECT_EQ(e.where(), "header");
    EXPECT_NE(std::string(e.what()).find("3000000000"), std::string::npos) << e.what();
  }
  std::ofstream(path, std::ios::trunc) << "VERSION 0.7\nFIELDS x y z\n";
  EXPECT_THROW(readCloud(path), FileError);
}
