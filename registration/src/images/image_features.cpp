#include <volchange/registration/image_features.h>

#include <volchange/common/error.h>

#include <exiv2/exiv2.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace volchange::registration {

bool FeatureOptions::IsValid(std::string* error) const {
  if (max_image_size != 0 && max_image_size < 64) {
    *error = "max_image_size must be 0 (original size) or at least 64 px";
    return false;
  }
  if (max_features < 16) {
    *error = "max_features must be at least 16";
    return false;
  }
  if (!(contrast_threshold > 0.0)) {
    *error = "contrast_threshold must be positive";
    return false;
  }
  return true;
}

namespace {

constexpr float kSiftUpscaleShiftPx = 0.25f;

cv::Mat readImage(const std::string& path, int flags) {
  const cv::Mat image = cv::imread(path, flags);
  if (image.empty()) throw FileError(path, "", "cannot read this image (missing, or not a format OpenCV decodes)");
  return image;
}

}  // namespace

double imagePixels(const std::string& path) {
  // The header says it (Exiv2 reads JPEG, PNG and TIFF headers without decoding): the image is decoded once
  // only, for its features. A format Exiv2 does not know is decoded.
  try {
    const Exiv2::Image::AutoPtr image = Exiv2::ImageFactory::open(path);
    image->readMetadata();
    if (image->pixelWidth() > 0 && image->pixelHeight() > 0)
      return static_cast<double>(image->pixelWidth()) * image->pixelHeight();
  } catch (const Exiv2::AnyError&) {
  }
  const cv::Mat image = readImage(path, cv::IMREAD_GRAYSCALE);
  return static_cast<double>(image.cols) * image.rows;
}

ImageFeatures extractFeatures(const std::string& path, const FeatureOptions& options) {
  const cv::Mat color = readImage(path, cv::IMREAD_COLOR);
  ImageFeatures f;
  f.original_width = color.cols;
  f.original_height = color.rows;
  cv::Mat work = color;
  const int long_side = std::max(color.cols, color.rows);
  if (options.max_image_size > 0 && long_side > options.max_image_size) {
    const double s = static_cast<double>(options.max_image_size) / long_side;
    cv::resize(color, work, cv::Size(), s, s, cv::INTER_AREA);
  }
  f.width = work.cols;
  f.height = work.rows;
  cv::Mat gray;
  cv::cvtColor(work, gray, cv::COLOR_BGR2GRAY);

  // SIFT's own nfeatures cap sorts by response but keeps ties in detection order; we cap ourselves
  // below with a stable sort so that the result never depends on OpenCV's internal threading.
  auto sift = cv::SIFT::create(0, 3, options.contrast_threshold, 10.0, 1.6);
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  sift->detectAndCompute(gray, cv::noArray(), kps, desc);
  std::vector<int> order(kps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (kps[a].response != kps[b].response) return kps[a].response > kps[b].response;
    if (kps[a].pt.y != kps[b].pt.y) return kps[a].pt.y < kps[b].pt.y;
    return kps[a].pt.x < kps[b].pt.x;
  });
  if (static_cast<int>(order.size()) > options.max_features) order.resize(options.max_features);

  f.keypoints.reserve(order.size());
  f.descriptors.resize(order.size() * 128);
  f.colors.reserve(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const cv::KeyPoint& kp = kps[order[k]];
    // OpenCV 4.6 doubles the image for SIFT's first octave with INTER_LINEAR (doubled pixel j at j/2 - 1/4)
    // and halves the coordinates back as if at j/2: every keypoint lies 1/4 pixel right of and below what
    // it saw, at every octave (opencv/opencv#23123; blobs at known centres: +0.239 px). Removed here so that
    // keypoints share the camera model's pixel centres, and the principal point is not biased by it.
    f.keypoints.emplace_back(kp.pt.x - kSiftUpscaleShiftPx, kp.pt.y - kSiftUpscaleShiftPx);
    const float* src = desc.ptr<float>(order[k]);
    // RootSIFT (Arandjelovic & Zisserman 2012): L1-normalise then square-root, so that the Euclidean
    // distance between descriptors behaves as the Hellinger kernel, which matches better than L2 SIFT.
    double l1 = 0.0;
    for (int j = 0; j < 128; ++j) l1 += std::abs(src[j]);
    float* dst = f.descriptors.data() + 128 * k;
    for (int j = 0; j < 128; ++j) dst[j] = l1 > 0.0 ? static_cast<float>(std::sqrt(std::abs(src[j]) / l1)) : 0.0f;
    const int x = std::clamp(static_cast<int>(std::lround(kp.pt.x)), 0, work.cols - 1);
    const int y = std::clamp(static_cast<int>(std::lround(kp.pt.y)), 0, work.rows - 1);
    const cv::Vec3b bgr = work.at<cv::Vec3b>(y, x);
    f.colors.push_back({bgr[2], bgr[1], bgr[0]});
  }
  return f;
}

}  // namespace volchange::registration
