#include "dense_view.h"

#include <volchange/common/error.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace volchange::dense {

using registration::CameraIntrinsics;

DenseView DenseView::make(const std::string& name, const std::string& path, const CameraIntrinsics& original,
                          const registration::CameraPose& pose, int max_image_size) {
  DenseView v;
  v.name = name;
  v.path = path;
  v.original = original;
  const int longer = std::max(original.width, original.height);
  const double s = (max_image_size > 0 && longer > max_image_size) ? static_cast<double>(max_image_size) / longer : 1.0;
  v.width = std::max(1, static_cast<int>(std::lround(original.width * s)));
  v.height = std::max(1, static_cast<int>(std::lround(original.height * s)));
  // Pixel centres scale about the image corner: x_working + 0.5 = (x_original + 0.5) * s.
  v.f = original.focal() * s;
  v.cx = (original.params[CameraIntrinsics::kCx] + 0.5) * s - 0.5;
  v.cy = (original.params[CameraIntrinsics::kCy] + 0.5) * s - 0.5;
  v.R = pose.rotation();
  v.t = pose.translation();
  v.centre = pose.centre();
  std::error_code ec;
  v.file_size = fs::file_size(path, ec);
  if (ec) throw FileError(path, "", "cannot read the image (listed in the model's images.txt): " + ec.message());
  const auto time = fs::last_write_time(path, ec);
  v.file_time = ec ? 0 : static_cast<std::int64_t>(time.time_since_epoch().count());
  return v;
}

cv::Mat DenseView::loadColour() const {
  cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  if (image.empty()) throw FileError(path, "", "cannot decode the image");
  if (image.cols != original.width || image.rows != original.height)
    throw FileError(path, "", "is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                                  " pixels; its camera in cameras.txt is " + std::to_string(original.width) + " x " +
                                  std::to_string(original.height));
  // Downscale first with pixel-area averaging (no aliasing), then one bilinear remap from the working
  // pinhole to the distorted, downscaled image.
  const double sx = static_cast<double>(width) / original.width, sy = static_cast<double>(height) / original.height;
  cv::Mat small = image;
  if (width != original.width || height != original.height) cv::resize(image, small, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  const auto& p = original.params;
  const bool distorted = p[CameraIntrinsics::kK1] != 0.0 || p[CameraIntrinsics::kK2] != 0.0 ||
                         p[CameraIntrinsics::kK3] != 0.0 || p[CameraIntrinsics::kP1] != 0.0 ||
                         p[CameraIntrinsics::kP2] != 0.0;
  if (!distorted && std::abs(sx - sy) < 1e-9) return small;
  cv::Mat map_x(height, width, CV_32F), map_y(height, width, CV_32F);
  for (int y = 0; y < height; ++y) {
    float* mx = map_x.ptr<float>(y);
    float* my = map_y.ptr<float>(y);
    for (int x = 0; x < width; ++x) {
      const double X[3] = {(x - cx) / f, (y - cy) / f, 1.0};
      double uv[2];
      registration::distortAndProject(p.data(), X, uv);
      mx[x] = static_cast<float>((uv[0] + 0.5) * sx - 0.5);
      my[x] = static_cast<float>((uv[1] + 0.5) * sy - 0.5);
    }
  }
  cv::Mat out;
  cv::remap(small, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat loadGrey(const DenseView& view) {
  cv::Mat grey, grey_f;
  cv::cvtColor(view.loadColour(), grey, cv::COLOR_BGR2GRAY);
  grey.convertTo(grey_f, CV_32F);
  return grey_f;
}

}  // namespace volchange::dense
