// Keypoint positions against known centres, and the synthetic scene's moved part against the part it
// was: the two conventions the accuracy tests rest on (a pixel centre at an integer coordinate; a moved
// structure showing the very texture it had).

#include <volchange/registration/image_features.h>
#include <volchange/registration/synthetic_uav_block.h>

#include <test_support.h>

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace volchange::registration {
namespace {

// Gaussian blobs centred on integer pixels of a 400 x 400 image: SIFT finds each at its centre, within
// its sub-pixel fit's error, at two scales (two octaves). OpenCV 4.6 alone puts them 0.24 px off.
TEST(FeaturePositions, BlobsAreFoundAtTheirPixelCentres) {
  volchange::test::TempDir dir;
  for (const double sigma : {3.0, 6.0}) {
    cv::Mat image(400, 400, CV_8UC3);
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) {
        double v = 0.0;
        for (int cy = 50; cy < 400; cy += 100)
          for (int cx = 50; cx < 400; cx += 100)
            v += std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2.0 * sigma * sigma));
        image.at<cv::Vec3b>(y, x) = cv::Vec3b::all(cv::saturate_cast<uchar>(40.0 + 180.0 * v));
      }
    const std::string path = dir.path() + "/blobs.png";
    ASSERT_TRUE(cv::imwrite(path, image));
    FeatureOptions options;
    options.max_image_size = 0;
    const ImageFeatures f = extractFeatures(path, options);
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    int n = 0;
    for (const Eigen::Vector2f& k : f.keypoints) {
      const Eigen::Vector2d d(k.x() - 50.0 - 100.0 * std::round((k.x() - 50.0) / 100.0),
                              k.y() - 50.0 - 100.0 * std::round((k.y() - 50.0) / 100.0));
      if (d.cwiseAbs().maxCoeff() < 2.0) {
        offset += d;
        ++n;
      }
    }
    ASSERT_GE(n, 16) << "sigma " << sigma;
    offset /= n;
    std::printf("blobs of sigma %.0f px: %d keypoints, mean offset from the centres %+.4f %+.4f px\n", sigma, n,
                offset.x(), offset.y());
    EXPECT_LT(offset.cwiseAbs().maxCoeff(), 0.05) << "sigma " << sigma;
  }
}

// The demolished part displaced by 1.5 m re-appears with its texture: its roof seen straight down at a
// point looks as the original roof did 1.5 m back, and the gap it leaves shows the ground.
TEST(SyntheticScene, MovedPartCarriesItsTexture) {
  SyntheticSceneOptions options;
  const SyntheticScene before = SyntheticScene::demolition(options, 0.0);
  const SyntheticScene removed = SyntheticScene::demolition(options, 0.5);
  options.demolished_part_offset = Eigen::Vector3d(1.5, 0.0, 0.0);
  const SyntheticScene moved = SyntheticScene::demolition(options, 0.5);
  const Eigen::Vector3d down(0.0, 0.0, -1.0);
  auto look = [&](const SyntheticScene& scene, double x, double y, double* t) {
    double intensity = -1.0;
    EXPECT_TRUE(scene.intersect(Eigen::Vector3d(x, y, 50.0), down, t, &intensity));
    return intensity;
  };
  double t_before, t_moved, t_removed;
  int differing = 0;
  for (int k = 0; k < 40; ++k) {
    const double x = 0.5 + 0.27 * k, y = -5.0 + 0.25 * k;  // over the removed half, x in (0, 12)
    const double was = look(before, x, y, &t_before), is = look(moved, x + 1.5, y, &t_moved);
    EXPECT_NEAR(t_before, 41.0, 1e-9);
    EXPECT_NEAR(t_moved, 41.0, 1e-9) << "x " << x + 1.5;
    EXPECT_NEAR(was, is, 1e-9) << "x " << x;
    look(removed, x, y, &t_removed);
    EXPECT_NEAR(t_removed, 50.0, 1e-9) << "x " << x;  // the part is gone: the ground
    if (std::abs(look(moved, x, y, &t_moved) - was) > 1e-3) ++differing;
  }
  EXPECT_GT(differing, 30) << "the part's texture did not move with it";
  look(moved, 0.75, 0.0, &t_moved);
  EXPECT_NEAR(t_moved, 50.0, 1e-9) << "the gap between the cut and the moved part shows the ground";
}

}  // namespace
}  // namespace volchange::registration
