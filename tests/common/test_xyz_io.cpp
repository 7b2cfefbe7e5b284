#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>
#include <volchange/common/xyz_io.h>

#include "test_cloud_io_support.h"
#include "test_support.h"

#include <fstream>

using namespace volchange;
using volchange::test::TempDir;

namespace {

std::string writeText(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void expectLineError(const std::string& path, const std::string& where, const std::string& what) {
  try {
    readCloud(path);
    ADD_FAILURE() << path << ": no error; expected one at " << where;
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(XyzRead, CsvWithAHeaderNamesTheFieldsAndFindsXyzInAnyColumnAndCase) {
  TempDir dir;
  const std::string path = writeText(dir, "a.csv",
                                     "Intensity, Z ,X,y,\"return number\"\n"
                                     "12,210.5,512345.25,5412345.5,1\n"
                                     "13,211.0,512346.00,5412340.0,2,\n");  // a trailing separator is tolerated
  const PointCloud c = readCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.shift, Eigen::Vector3d(512300.0, 5412300.0, 200.0));
  EXPECT_NEAR(c.global(0).x(), 512345.25, 1e-6);
  EXPECT_NEAR(c.global(0).y(), 5412345.5, 1e-6);
  EXPECT_NEAR(c.global(1).z(), 211.0, 1e-6);
  ASSERT_EQ(c.fields.size(), 2u);
  EXPECT_EQ(c.fields[0].name, "Intensity");
  EXPECT_EQ(c.fields[0].type, FieldType::Float64);
  EXPECT_EQ(c.fields[0].values, (std::vector<double>{12, 13}));
  EXPECT_EQ(c.fields[1].name, "return_number");
  EXPECT_EQ(c.fields[1].values, (std::vector<double>{1, 2}));
  EXPECT_NE(c.source.version.find("comma"), std::string::npos);
}

TEST(XyzRead, WithoutAHeaderTheFirstThreeColumnsAreXyzAndTheRestAreNumbered) {
  TempDir dir;
  const std::string path = writeText(dir, "b.xyz", "1.5 2.5\t3.5 7 -8\n\n  4 5 6 9 -10  \r\n");
  const PointCloud c = readCloud(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_TRUE(c.shift.isZero());
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, 2.5f, 3.5f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  ASSERT_EQ(c.fields.size(), 2u);
  EXPECT_EQ(c.fields[0].name, "field_4");
  EXPECT_EQ(c.fields[1].name, "field_5");
  EXPECT_EQ(c.fields[1].values, (std::vector<double>{-8, -10}));
}

TEST(XyzRead, CommentPrefixedHeadersAndPtsCountLinesAreTolerated) {
  TempDir dir;
  const PointCloud asc = readCloud(writeText(dir, "c.asc", "//X,Y,Z,Rf\n1,2,3,0.5\n4,5,6,0.25\n"));
  ASSERT_EQ(asc.size(), 2u);
  ASSERT_EQ(asc.fields.size(), 1u);
  EXPECT_EQ(asc.fields[0].name, "Rf");

  const PointCloud hash = readCloud(writeText(dir, "d.txt", "# exported by hand\n# x y z scalar\n1 2 3 4\n"));
  ASSERT_EQ(hash.size(), 1u);
  EXPECT_EQ(hash.fields.at(0).name, "scalar");
  EXPECT_EQ(hash.source.warnings.size(), 1u) << "the first comment line is reported as skipped";

  const PointCloud pts = readCloud(writeText(dir, "e.pts", "2\n1 2 3 -100 10 20 30\n4 5 6 -90 40 50 60\n"));
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts.fields.size(), 4u);
  EXPECT_EQ(pts.fields[3].values, (std::vector<double>{30, 60}));
}

TEST(XyzRead, BadLinesNameTheLineAndWhatWasExpected) {
  TempDir dir;
  expectLineError(writeText(dir, "f.csv", "x,y,z\n1,2,3\n4,5\n"), "line 3", "expected 3 comma-separated values, found 2");
  expectLineError(writeText(dir, "g.xyz", "1 2 3\n4 5 6\n7 8 nine\n"), "line 3", "column 3: 'nine' is not a number");
  expectLineError(writeText(dir, "h.xyz", "1 2\n3 4\n"), "line 1", "at least 3 columns");
  expectLineError(writeText(dir, "i.txt", "hello\nworld\n"), "line 2", "numeric data");
}

TEST(XyzRead, NanPointsAreSkippedAndCounted) {
  TempDir dir;
  const PointCloud c = readCloud(writeText(dir, "j.xyz", "1 2 3\nnan 2 3\n4 5 6\n"));
  ASSERT_EQ(c.size(), 2u);
  ASSERT_EQ(c.source.warnings.size(), 1u);
  EXPECT_NE(c.source.warnings[0].find("line 2"), std::string::npos) << c.source.warnings[0];
}

TEST(XyzRoundTrip, UtmCoordinatesSurviveToATenthOfAMillimetreAndFieldsExactly) {
  TempDir dir;
  const PointCloud original = test::makeSurveyCloud(5000, true);
  for (const char* name : {"round.csv", "round.xyz", "round.txt"}) {
    const std::string path = dir.file(name);
    writeCloud(path, original);
    const std::string head = test::readText(path).substr(0, 200);
    EXPECT_EQ(head.rfind(std::string(name).find("csv") != std::string::npos ? "x,y,z,intensity" : "x y z intensity", 0), 0u)
        << head;
    const PointCloud back = readCloud(path);
    ASSERT_EQ(back.size(), original.size()) << name;
    EXPECT_LT(test::maxGlobalError(original, back), 1e-4) << name;
    ASSERT_EQ(back.fields.size(), original.fields.size());
    for (std::size_t f = 0; f < original.fields.size(); ++f) {
      EXPECT_EQ(back.fields[f].name, original.fields[f].name);
      // Text columns read back as float64: a float32 field comes back as the decimal that names its float.
      const bool single = original.fields[f].type == FieldType::Float32;
      for (std::size_t i = 0; i < original.size(); ++i) {
        const double a = back.fields[f].values[i], b = original.fields[f].values[i];
        if (single) ASSERT_EQ(float(a), float(b)) << name << " " << original.fields[f].name << " " << i;
        else ASSERT_EQ(a, b) << name << " " << original.fields[f].name << " " << i;
      }
    }
  }
}
