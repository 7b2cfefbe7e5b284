#include "dense_checks/dense_checks.h"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>

namespace volchange::dense_checks {

namespace {

/// nanoflann's view of a point vector.
struct Points {
  const std::vector<Eigen::Vector3d>& p;
  std::size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return p[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Points>, Points, 3>;

bool inFrame(const strecha::TrueCamera& c, const Eigen::Vector3d& X) {
  Eigen::Vector2d uv;
  return c.project(X, &uv) && uv.x() >= 0.0 && uv.y() >= 0.0 && uv.x() < c.width && uv.y() < c.height;
}

}  // namespace

registration::ImageBlock trueBlock(const strecha::StrechaSet& set, const std::vector<std::string>& images,
                                   const std::string& image_dir) {
  registration::ImageBlock block;
  for (const auto& name : images) {
    const strecha::TrueCamera& c = set.camera(name);
    registration::BlockCamera camera;
    camera.intrinsics = c.intrinsics();
    camera.fixed = true;
    block.cameras.push_back(camera);
    registration::BlockImage image;
    image.name = name;
    image.path = image_dir.empty() ? set.imagePath(name) : image_dir + "/" + name;
    image.camera = static_cast<int>(block.cameras.size()) - 1;
    image.pose = c.pose;
    image.registered = image.fixed = true;
    block.images.push_back(image);
  }
  return block;
}

std::vector<double> nearestDistances(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  std::vector<double> out(from.size(), std::numeric_limits<double>::infinity());
  if (to.empty()) return out;
  const Points points{to};
  const Tree tree(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  for (std::size_t i = 0; i < from.size(); ++i) {
    std::uint32_t index = 0;
    double squared = 0.0;
    tree.knnSearch(from[i].data(), 1, &index, &squared);
    out[i] = std::sqrt(squared);
  }
  return out;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

std::vector<strecha::TrueCamera> camerasOf(const strecha::StrechaSet& set, const std::vector<std::string>& images) {
  std::vector<strecha::TrueCamera> out;
  for (const auto& name : images) out.push_back(set.camera(name));
  return out;
}

double gsdOnFace(const strecha::PlanarFace& face, const std::vector<strecha::TrueCamera>& cameras, int max_image_size) {
  const Eigen::Vector3d centre = face.origin + 0.5 * face.width * face.u + 0.5 * face.height * face.v;
  std::vector<double> gsd;
  for (const auto& c : cameras) {
    if (!inFrame(c, centre)) continue;
    const int long_side = std::max(c.width, c.height);
    const double scale = max_image_size > 0 && max_image_size < long_side ? double(max_image_size) / long_side : 1.0;
    gsd.push_back(c.pose.toCamera(centre).z() / (0.5 * (c.K(0, 0) + c.K(1, 1)) * scale));
  }
  return median(gsd);
}

FaceCheck checkFace(const std::vector<Eigen::Vector3d>& cloud, const strecha::PlanarFace& face, double band,
                    double step, double cover_distance, const std::vector<strecha::TrueCamera>& cameras,
                    int min_views) {
  FaceCheck check;
  const Eigen::Vector3d n = face.normal().normalized();
  std::vector<double> distances;
  std::vector<Eigen::Vector3d> near;  // what may cover a sample
  for (const auto& X : cloud) {
    const Eigen::Vector3d d = X - face.origin;
    const double s = d.dot(face.u), t = d.dot(face.v), h = std::abs(d.dot(n));
    const double margin = cover_distance;
    if (s < -margin || t < -margin || s > face.width + margin || t > face.height + margin) continue;
    if (h <= std::max(band, cover_distance)) near.push_back(X);
    if (s < 0.0 || t < 0.0 || s > face.width || t > face.height || h > band) continue;
    distances.push_back(h);
  }
  check.points = distances.size();
  check.median_distance = median(distances);
  const Points points{near};
  const std::unique_ptr<Tree> tree =
      near.empty() ? nullptr : std::make_unique<Tree>(3, points, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  std::size_t covered = 0;
  for (double s = 0.5 * step; s < face.width; s += step)
    for (double t = 0.5 * step; t < face.height; t += step) {
      const Eigen::Vector3d X = face.origin + s * face.u + t * face.v;
      int views = 0;
      for (const auto& c : cameras) views += inFrame(c, X) ? 1 : 0;
      if (views < min_views) continue;
      ++check.samples;
      if (!tree) continue;
      std::uint32_t index = 0;
      double squared = 0.0;
      tree->knnSearch(X.data(), 1, &index, &squared);
      covered += squared <= cover_distance * cover_distance ? 1 : 0;
    }
  check.coverage = check.samples > 0 ? double(covered) / double(check.samples) : 0.0;
  return check;
}

std::vector<std::uint8_t> hiddenByObject(const std::vector<Eigen::Vector3d>& cloud, const strecha::PlanarObject& object,
                                         const std::vector<strecha::TrueCamera>& cameras) {
  std::vector<std::uint8_t> hidden(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int in_frame = 0, blocked = 0;
    for (const auto& c : cameras) {
      if (!inFrame(c, cloud[i])) continue;
      ++in_frame;
      const Eigen::Vector3d C = c.centre();
      const double range = (cloud[i] - C).norm();
      const Eigen::Vector3d dir = (cloud[i] - C) / range;
      for (const auto& f : object.faces) {
        double distance = 0.0;
        Eigen::Vector2d st;
        if (f.intersect(C, dir, &distance, &st) && distance < range * (1.0 - 1e-3)) {
          ++blocked;
          break;
        }
      }
    }
    hidden[i] = in_frame > 0 && blocked == in_frame ? 1 : 0;
  }
  return hidden;
}

double loadAverage() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

}  // namespace volchange::dense_checks
