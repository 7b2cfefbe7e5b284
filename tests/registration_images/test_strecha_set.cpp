// The Strecha support library against the images themselves: the true cameras' convention checked by
// features matched between two real images (they must satisfy the true epipolar geometry, and would not
// the other way round), the splits, and a box rendered into two images: features matched on it
// triangulate, through the true cameras, onto its returned geometry.

#include <strecha/strecha_set.h>

#include "test_support.h"

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <filesystem>
#include <set>

namespace volchange::strecha {
namespace {

struct Match {
  Eigen::Vector2d a, b;  ///< original pixels
};

// SIFT matches (ratio 0.75) between two images read at \p scale of their size, in original pixels.
std::vector<Match> siftMatches(const cv::Mat& a, const cv::Mat& b, double scale, const cv::Mat& mask_a = cv::Mat()) {
  auto sift = cv::SIFT::create(4000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db, ga, gb;
  cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
  sift->detectAndCompute(ga, mask_a, ka, da);
  sift->detectAndCompute(gb, cv::Mat(), kb, db);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(da, db, knn, 2);
  std::vector<Match> out;
  auto original = [scale](const cv::Point2f& p) { return Eigen::Vector2d((p.x + 0.5) / scale - 0.5, (p.y + 0.5) / scale - 0.5); };
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.75f * m[1].distance)
      out.push_back({original(ka[m[0].queryIdx].pt), original(kb[m[0].trainIdx].pt)});
  return out;
}

cv::Mat readScaled(const std::string& path, double scale) {
  cv::Mat full = cv::imread(path, cv::IMREAD_COLOR), out;
  cv::resize(full, out, cv::Size(), scale, scale, cv::INTER_AREA);
  return out;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& t) {
  Eigen::Matrix3d m;
  m << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  return m;
}

// Median distance of b's point to the epipolar line of a's, original pixels.
double medianEpipolarDistance(const TrueCamera& ca, const TrueCamera& cb, const std::vector<Match>& matches) {
  const Eigen::Matrix3d R = cb.rotation() * ca.rotation().transpose();
  const Eigen::Vector3d t = cb.pose.translation() - R * ca.pose.translation();
  const Eigen::Matrix3d F = cb.K.inverse().transpose() * skew(t) * R * ca.K.inverse();
  std::vector<double> d;
  for (const auto& m : matches) {
    const Eigen::Vector3d l = F * m.a.homogeneous();
    d.push_back(std::abs(l.dot(m.b.homogeneous())) / l.head<2>().norm());
  }
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// Midpoint of the two rays' closest approach.
Eigen::Vector3d triangulate(const TrueCamera& ca, const TrueCamera& cb, const Match& m) {
  const Eigen::Vector3d oa = ca.centre(), ob = cb.centre(), da = ca.ray(m.a), db = cb.ray(m.b);
  Eigen::Matrix2d A;
  A << da.dot(da), -da.dot(db), da.dot(db), -db.dot(db);
  const Eigen::Vector2d st = A.inverse() * Eigen::Vector2d((ob - oa).dot(da), (ob - oa).dot(db));
  return 0.5 * (oa + st(0) * da + ob + st(1) * db);
}

TEST(StrechaSet, TrueCamerasSatisfyTheEpipolarGeometryOfMatchedFeatures) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/fountain-P11");
  const StrechaSet set = readStrechaSet(dir);
  ASSERT_EQ(set.cameras.size(), 11u);
  EXPECT_TRUE(set.rotation_was_transposed) << "the files hold camera-to-world rotations";
  EXPECT_LT(set.orthonormality_error, 1e-5);
  EXPECT_NEAR(set.focal(), 2761.8, 0.1);
  const TrueCamera &a = set.camera("0004.jpg"), &b = set.camera("0005.jpg");
  EXPECT_EQ(a.width, 3072);
  const double scale = 0.5;
  const auto matches = siftMatches(readScaled(set.imagePath(a.name), scale), readScaled(set.imagePath(b.name), scale), scale);
  ASSERT_GT(matches.size(), 300u);
  const double right = medianEpipolarDistance(a, b, matches);
  std::printf("fountain-P11 0004-0005: %zu matches, median epipolar distance %.2f px\n", matches.size(), right);
  EXPECT_LT(right, 1.5);
  // The other reading of the rotation puts the matches tens of pixels off their lines.
  TrueCamera wa = a, wb = b;
  wa.pose = registration::CameraPose::fromRotationAndCentre(a.rotation().transpose(), a.centre());
  wb.pose = registration::CameraPose::fromRotationAndCentre(b.rotation().transpose(), b.centre());
  EXPECT_GT(medianEpipolarDistance(wa, wb, matches), 20.0);
}

TEST(StrechaSet, SplitsPartitionTheImages) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/Herz-Jesus-P25");
  const StrechaSet set = readStrechaSet(dir);
  ASSERT_EQ(set.cameras.size(), 25u);
  for (const Split split : {Split::EvenOdd, Split::Halves}) {
    const auto dates = splitDates(set, split);
    EXPECT_EQ(dates[0].size(), 13u);
    EXPECT_EQ(dates[1].size(), 12u);
    std::set<std::string> all(dates[0].begin(), dates[0].end());
    all.insert(dates[1].begin(), dates[1].end());
    EXPECT_EQ(all.size(), 25u);
    EXPECT_EQ(parseSplit(splitName(split)), split);
  }
  EXPECT_EQ(splitDates(set, Split::EvenOdd)[1].front(), "0001.jpg");
  EXPECT_EQ(splitDates(set, Split::Halves)[1].front(), "0013.jpg");
  EXPECT_THROW(parseSplit("thirds"), std::invalid_argument);
  EXPECT_THROW(readStrechaSet(dir + "/no-such-set"), std::runtime_error);
}

TEST(StrechaSet, RenderedBoxTriangulatesOntoItsGeometryFromTwoViews) {
  VOLCHANGE_REQUIRE_SHARED(dir, "strecha/fountain-P11");
  const StrechaSet set = readStrechaSet(dir);
  const std::vector<std::string> views = {"0003.jpg", "0004.jpg", "0005.jpg"};
  const PlanarObject box = boxInFrontOfScene(set, views, 0.25);
  ASSERT_EQ(box.faces.size(), 5u);
  const double scale = 0.5;
  cv::Mat images[2], masks[2];
  double covered[2];
  for (int i = 0; i < 2; ++i) {
    images[i] = readScaled(set.imagePath(views[i]), scale);
    covered[i] = paintObject(set.camera(views[i]), box, &images[i], &masks[i]);
    EXPECT_GT(covered[i], 0.15) << views[i];
    EXPECT_LT(covered[i], 0.40) << views[i];
    EXPECT_NEAR(cv::countNonZero(masks[i]) / static_cast<double>(masks[i].total()), covered[i], 0.01);
  }
  // Features on the box (masked in the first image) matched into the second, triangulated through the true
  // cameras: on the box's surface to the matching's precision (a pixel is ~2 mm at 3 m at full size).
  const auto matches = siftMatches(images[0], images[1], scale, masks[0]);
  ASSERT_GT(matches.size(), 100u);
  std::vector<double> off;
  for (const auto& m : matches) off.push_back(box.distance(triangulate(set.camera(views[0]), set.camera(views[1]), m)));
  std::sort(off.begin(), off.end());
  const double median = off[off.size() / 2], p90 = off[off.size() * 9 / 10];
  const double depth = (box.faces[0].origin - set.camera(views[0]).centre()).norm();
  std::printf("box %.2f x %.2f x %.2f m at %.1f m; coverage %.2f %.2f; %zu matches on it, off its surface: median %.1f mm, "
              "90%% %.1f mm\n", box.faces[0].width, box.faces[0].height, box.faces[2].width, depth, covered[0], covered[1],
              matches.size(), 1000.0 * median, 1000.0 * p90);
  EXPECT_LT(median, 0.005);
  EXPECT_LT(p90, 0.02);
  EXPECT_NEAR(box.volume(), box.faces[0].width * box.faces[0].height * box.faces[0].width / 2.0, 1e-9);

  // Written as a folder of the whole set: painted images where the box is seen, links elsewhere.
  test::TempDir tmp;
  const RenderedImages r = renderObjectIntoImages(set, box, {"0004.jpg"}, tmp.file("images"));
  EXPECT_EQ(r.painted, std::vector<std::string>{"0004.jpg"});
  EXPECT_GT(r.coverage.at("0004.jpg"), 0.15);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(r.image_dir)) files += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 11);
  EXPECT_TRUE(std::filesystem::is_symlink(r.image_dir + "/0000.jpg"));
  EXPECT_FALSE(std::filesystem::exists(tmp.file("images.partial")));
}

}  // namespace
}  // namespace volchange::strecha
