#include "series_render.h"

#include <volchange/common/atomic_file.h>
#include <volchange/common/error.h>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

namespace volchange::cli {

namespace {
const char* const kFields[] = {"red", "green", "blue", "scalar_change_interval", "scalar_change_sign"};
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void intervalColour(int interval, std::uint8_t rgb[3]) {
  static const std::uint8_t kPalette[][3] = {{228, 26, 28},  {55, 126, 184}, {77, 175, 74},  {152, 78, 163},
                                             {255, 127, 0},  {166, 86, 40},  {247, 129, 191}, {0, 160, 160}};
  const auto& c = kPalette[(std::max(1, interval) - 1) % 8];
  std::copy(c, c + 3, rgb);
}

void appendChanges(PointCloud& changes, const PointCloud& cloud, const std::vector<std::uint8_t>& changed,
                   int interval, int sign) {
  if (changes.fields.empty()) {
    changes.shift = cloud.shift;
    changes.addField("red", FieldType::UInt8);
    changes.addField("green", FieldType::UInt8);
    changes.addField("blue", FieldType::UInt8);
    changes.addField("scalar_change_interval", FieldType::UInt16);
    changes.addField("scalar_change_sign", FieldType::Int8);
  }
  if ((changes.shift - cloud.shift).cwiseAbs().maxCoeff() > 1e-9)
    throw Error("changes_by_date: the dates of a series must share one shift");
  std::uint8_t rgb[3];
  intervalColour(interval, rgb);
  const double values[5] = {double(rgb[0]), double(rgb[1]), double(rgb[2]), double(interval), double(sign)};
  ScalarField* fields[5];
  for (int f = 0; f < 5; ++f) fields[f] = changes.field(kFields[f]);
  for (std::size_t i = 0; i < changed.size() && i < cloud.size(); ++i) {
    if (!changed[i]) continue;
    changes.points.push_back(cloud.points[i]);
    for (int f = 0; f < 5; ++f) fields[f]->values.push_back(values[f]);
  }
}

void appendChangePoints(PointCloud& changes, const PointCloud& more) {
  if (more.fields.empty()) return;
  if (changes.fields.empty()) {
    changes = more;
    return;
  }
  if ((changes.shift - more.shift).cwiseAbs().maxCoeff() > 1e-9)
    throw Error("changes_by_date: the dates of a series must share one shift");
  changes.points.insert(changes.points.end(), more.points.begin(), more.points.end());
  for (const char* name : kFields) {
    const auto& from = more.field(name)->values;
    auto& to = changes.field(name)->values;
    to.insert(to.end(), from.begin(), from.end());
  }
}

namespace {

struct View {
  Eigen::Vector3d right, up, forward;  // orthographic camera axes; forward points away from the viewer
};

void writePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) throw FileError(path, "", "PNG encoding failed");
  writeFileAtomically(path, [&](std::ostream& out) { out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size()); });
}

void render(const PointCloud& changes, const std::vector<std::string>& labels, const View& view,
            const std::string& title, const std::string& path) {
  const int width = 1400, legend_h = 30 + 24 * static_cast<int>(labels.size()), margin = 30;
  const std::size_t n = changes.size();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Eigen::Vector3d> projected(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = changes.points[i].cast<double>();
    projected[i] = {p.dot(view.right), p.dot(view.up), p.dot(view.forward)};
    lo = lo.cwiseMin(projected[i].head<2>());
    hi = hi.cwiseMax(projected[i].head<2>());
  }
  if (n == 0) lo = hi = Eigen::Vector2d::Zero();
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
  const double scale = (width - 2.0 * margin) / extent.x();
  const int plot_h = std::clamp(static_cast<int>(extent.y() * scale), 200, 1100);
  const double s = std::min(scale, (plot_h) / extent.y());
  const int height = plot_h + 2 * margin + legend_h + 30;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat depth(height, width, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  // Splats about as wide as the mean spacing of the points on the image.
  const double spacing_px = n ? std::sqrt(extent.x() * extent.y() * s * s / n) : 1.0;
  const int r = std::clamp(static_cast<int>(std::lround(0.6 * spacing_px)), 1, 4);
  double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
  for (const auto& q : projected) dmin = std::min(dmin, q.z()), dmax = std::max(dmax, q.z());
  const ScalarField *red = changes.field("red"), *green = changes.field("green"), *blue = changes.field("blue");
  const int top = 30 + margin;
  for (std::size_t i = 0; i < n; ++i) {
    const int u = static_cast<int>(margin + (projected[i].x() - lo.x()) * s);
    const int v = static_cast<int>(top + plot_h - (projected[i].y() - lo.y()) * s);
    const float d = static_cast<float>(projected[i].z());
    // Nearer points brighter: depth cue on the oblique view, height cue on the top view.
    const double shade = 1.0 - 0.45 * (dmax > dmin ? (d - dmin) / (dmax - dmin) : 0.0);
    const cv::Vec3b colour(static_cast<uchar>(blue->values[i] * shade), static_cast<uchar>(green->values[i] * shade),
                           static_cast<uchar>(red->values[i] * shade));
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        const int x = u + du, y = v + dv;
        if (du * du + dv * dv > r * r || x < 0 || y < 0 || x >= width || y >= height) continue;
        float& z = depth.at<float>(y, x);
        if (d < z) z = d, image.at<cv::Vec3b>(y, x) = colour;
      }
  }
  cv::putText(image, title, {margin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  int ly = top + plot_h + margin + 10;
  cv::putText(image, "change intervals (brighter = nearer / higher):", {margin, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (std::size_t k = 0; k < labels.size(); ++k) {
    ly += 24;
    std::uint8_t rgb[3];
    intervalColour(static_cast<int>(k) + 1, rgb);
    cv::rectangle(image, {margin, ly - 14}, {margin + 28, ly + 2}, cv::Scalar(rgb[2], rgb[1], rgb[0]), cv::FILLED);
    cv::putText(image, std::to_string(k + 1) + ": " + labels[k], {margin + 38, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  writePng(path, image);
}

}  // namespace

void renderChanges(const PointCloud& changes, const std::vector<std::string>& interval_labels,
                   const std::string& top_png, const std::string& oblique_png) {
  render(changes, interval_labels, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()},
         "Changes by interval - top view (north up)", top_png);
  // From the south-west, 35 degrees above the horizon.
  const double azimuth = 40.0 * kPi / 180.0, elevation = 35.0 * kPi / 180.0;
  const Eigen::Vector3d right(std::cos(azimuth), -std::sin(azimuth), 0.0);
  const Eigen::Vector3d horizontal_forward(std::sin(azimuth), std::cos(azimuth), 0.0);
  const Eigen::Vector3d forward = std::cos(elevation) * horizontal_forward - std::sin(elevation) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up = right.cross(forward).normalized();
  render(changes, interval_labels, {right, up, forward}, "Changes by interval - oblique view from the south-west",
         oblique_png);
}

}  // namespace volchange::cli
