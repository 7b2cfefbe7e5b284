// readCloudPair: two dates read at once, the second in the first's shift, the same clouds as two reads
// one after the other, and every failure an error naming its file (never a wait for ever).

#include <volchange/common/cloud_io.h>
#include <volchange/common/error.h>

#include "test_cloud_io_support.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace volchange;
using volchange::test::TempDir;

namespace {

/// A cloud whose first point lies in another 100 m shift cell than \p survey's first point, so that an
/// automatic shift of its own would differ from the survey's.
PointCloud elsewhere(const PointCloud& survey) {
  PointCloud c = survey;
  c.points.front() += Eigen::Vector3f(140.0f, -130.0f, 35.0f);
  return c;
}

void expectSameCloud(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.shift, b.shift);
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
  ASSERT_EQ(a.fields.size(), b.fields.size());
  for (std::size_t f = 0; f < a.fields.size(); ++f) EXPECT_EQ(a.fields[f].values, b.fields[f].values);
}

std::string fileErrorText(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError)";
}

}  // namespace

TEST(CloudPairRead, TheTargetComesInTheReferencesShiftAndBothAsReadOneAfterTheOther) {
  TempDir dir;
  const PointCloud reference = test::makeSurveyCloud(200000, true, 3);
  const PointCloud target = elsewhere(test::makeSurveyCloud(180000, true, 4));
  writeCloud(dir.file("reference.ply"), reference);
  writeCloud(dir.file("target.las"), target);

  const PointCloud first = readCloud(dir.file("reference.ply"));
  ReadOptions same_shift;
  same_shift.shift = ShiftPolicy::fixed(first.shift);
  const PointCloud second = readCloud(dir.file("target.las"), same_shift);
  ASSERT_NE(readCloud(dir.file("target.las")).shift, first.shift) << "the target's own shift must differ for the test to bite";

  for (int threads : {1, 2}) {
    const auto [r, t] = readCloudPair(dir.file("reference.ply"), dir.file("target.las"), {}, threads);
    expectSameCloud(r, first);
    expectSameCloud(t, second);
    EXPECT_EQ(t.shift, r.shift) << threads << " threads";
  }
}

TEST(CloudPairRead, AnUnreadableOrEmptyFileIsAnErrorNamingItWhateverTheThreads) {
  TempDir dir;
  writeCloud(dir.file("good.ply"), test::makeSurveyCloud(1000, true));
  {
    std::ofstream bad(dir.file("bad.ply"));
    bad << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n";
  }
  {
    // No valid point: the reference never chooses a shift from a point; the target must still be read.
    std::ofstream nan(dir.file("nan.xyz"));
    nan << "nan 1 2\n3 nan 4\n";
  }
  for (int threads : {1, 2}) {
    EXPECT_NE(fileErrorText([&] { readCloudPair(dir.file("missing.ply"), dir.file("good.ply"), {}, threads); })
                  .find("missing.ply"),
              std::string::npos);
    EXPECT_NE(fileErrorText([&] { readCloudPair(dir.file("good.ply"), dir.file("bad.ply"), {}, threads); }).find("bad.ply"),
              std::string::npos);
    EXPECT_NE(fileErrorText([&] { readCloudPair(dir.file("bad.ply"), dir.file("missing.ply"), {}, threads); })
                  .find("bad.ply"),
              std::string::npos)
        << "the reference's error comes first";
    const auto [r, t] = readCloudPair(dir.file("nan.xyz"), dir.file("good.ply"), {}, threads);
    EXPECT_TRUE(r.empty());
    EXPECT_EQ(t.size(), 1000u);
  }
}
