#include "dense_checks/dense_checks.h"

#include <volchange/common/cloud_io.h>
#include <volchange/dense/densify.h>
#include <volchange/filters/pair_change.h>

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include <algorithm>
#include <chrono>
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
                                         const std::vector<strecha::TrueCamera>& cameras, int min_views) {
  std::vector<std::uint8_t> hidden(cloud.size(), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    int in_frame = 0, seen = 0;
    for (const auto& c : cameras) {
      if (!inFrame(c, cloud[i])) continue;
      ++in_frame;
      const Eigen::Vector3d C = c.centre();
      const double range = (cloud[i] - C).norm();
      const Eigen::Vector3d dir = (cloud[i] - C) / range;
      bool blocked = false;
      for (const auto& f : object.faces) {
        double distance = 0.0;
        Eigen::Vector2d st;
        blocked = blocked || (f.intersect(C, dir, &distance, &st) && distance < range * (1.0 - 1e-3));
      }
      seen += blocked ? 0 : 1;
    }
    hidden[i] = in_frame >= min_views && seen < min_views ? 1 : 0;
  }
  return hidden;
}

Eigen::Matrix3d uprightRotation(const std::vector<strecha::TrueCamera>& cameras) {
  Eigen::Vector3d down = Eigen::Vector3d::Zero();
  for (const auto& c : cameras) down += c.rotation().row(1).transpose();  // the image's y axis in the world
  return Eigen::Quaterniond::FromTwoVectors(-down.normalized(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

namespace {

struct Dense {
  dense::DensifySummary summary;
  PointCloud cloud;
  std::vector<Eigen::Vector3d> points;  ///< global
};

Dense densifyImages(const strecha::StrechaSet& set, const std::vector<std::string>& images, const std::string& image_dir,
                    const std::string& out, const StrechaDenseOptions& options, std::vector<std::string>* reports) {
  dense::DensifyOptions o = options.densify;
  o.max_image_size = options.max_image_size;
  o.threads = options.threads;
  Dense d;
  d.summary = dense::densify(trueBlock(set, images, image_dir), Eigen::Vector3d::Zero(), out, o);
  reports->push_back(out + ": " + d.summary.FullReport());
  ReadOptions unshifted;  // a Strecha frame is metres about its origin
  unshifted.shift = ShiftPolicy::none();
  d.cloud = readCloud(out, unshifted);
  for (std::size_t i = 0; i < d.cloud.size(); ++i) d.points.push_back(d.cloud.global(i));
  return d;
}

/// \p cloud turned by \p R about the origin (its shift zero): points and normals.
PointCloud rotated(PointCloud cloud, const Eigen::Matrix3d& R) {
  const Eigen::Matrix3f Rf = R.cast<float>();
  for (auto& p : cloud.points) p = Rf * p;
  ScalarField *nx = cloud.field("nx"), *ny = cloud.field("ny"), *nz = cloud.field("nz");
  if (nx && ny && nz)
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3d n = R * Eigen::Vector3d(nx->values[i], ny->values[i], nz->values[i]);
      nx->values[i] = n.x();
      ny->values[i] = n.y();
      nz->values[i] = n.z();
    }
  return cloud;
}

}  // namespace

StrechaDenseReport measureStrechaSet(const std::string& set_dir, const std::string& work,
                                     const StrechaDenseOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  StrechaDenseReport r;
  const strecha::StrechaSet set = strecha::readStrechaSet(set_dir);
  const auto halves = strecha::splitDates(set, strecha::Split::EvenOdd);
  r.set = set.name;
  r.even_images = halves[0].size();
  r.odd_images = halves[1].size();

  // 1. The two halves.
  Dense even;
  if (options.halves || options.change)
    even = densifyImages(set, halves[0], "", work + "/even/dense.ply", options, &r.densify_reports);
  if (options.halves) {
    const Dense odd = densifyImages(set, halves[1], "", work + "/odd/dense.ply", options, &r.densify_reports);
    r.gsd = 0.5 * (even.summary.median_gsd + odd.summary.median_gsd);
    r.even_to_odd_m = median(nearestDistances(even.points, odd.points));
    r.odd_to_even_m = median(nearestDistances(odd.points, even.points));
    // Nothing changed between the halves: what the comparator flags there is false change.
    PairChangeOptions halves_options;
    halves_options.detection.threads = halves_options.volume.threads = options.threads;
    const Eigen::Matrix3d up = uprightRotation(camerasOf(set, set.imageNames()));
    const PairChange same = comparePair(rotated(even.cloud, up), rotated(odd.cloud, up), halves_options);
    for (auto c : same.reference_changed) r.halves_even_changed += c;
    for (auto c : same.target_changed) r.halves_odd_changed += c;
    r.halves_even = even.points.size(), r.halves_odd = odd.points.size();
  }

  // 2. The wall painted into the odd images.
  if (!options.wall) {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return r;
  }
  const strecha::PlanarObject wall =
      strecha::wallInFrontOfScene(set, halves[1], options.coverage, options.depth_fraction, options.seed);
  const strecha::PlanarFace& face = wall.faces.front();
  const strecha::RenderedImages rendered = strecha::renderObjectIntoImages(set, wall, halves[1], work + "/images_wall");
  r.wall_width = face.width;
  r.wall_height = face.height;
  r.wall_images = rendered.painted.size();
  for (const auto& [name, c] : rendered.coverage) r.wall_pixel_fraction += c / static_cast<double>(rendered.coverage.size());
  const Dense with_wall =
      densifyImages(set, halves[1], rendered.image_dir, work + "/odd_wall/dense.ply", options, &r.densify_reports);
  const auto odd_cameras = camerasOf(set, halves[1]);
  r.wall_gsd = gsdOnFace(face, odd_cameras, options.max_image_size);
  const double band = 10.0 * r.wall_gsd;
  r.wall = checkFace(with_wall.points, face, band, r.wall_gsd, 2.0 * r.wall_gsd, odd_cameras, 3);

  // 3. The change between the even cloud and the odd one with the wall.
  if (!options.change) {
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return r;
  }
  PairChangeOptions change_options;
  change_options.detection.threads = change_options.volume.threads = options.threads;
  const Eigen::Matrix3d up = uprightRotation(camerasOf(set, set.imageNames()));
  const PairChange change = comparePair(rotated(even.cloud, up), rotated(with_wall.cloud, up), change_options);
  r.detection_report = change.detection.BriefReport();
  r.volume_report = change.volume.BriefReport();
  const Eigen::Vector3d n = face.normal().normalized();
  for (std::size_t i = 0; i < with_wall.points.size(); ++i) {
    const Eigen::Vector3d d = with_wall.points[i] - face.origin;
    const double s = d.dot(face.u), t = d.dot(face.v);
    if (s < 0.0 || t < 0.0 || s > face.width || t > face.height || std::abs(d.dot(n)) > band) continue;
    ++r.on_wall;
    r.on_wall_changed += change.target_changed[i] ? 1 : 0;
  }
  const auto hidden = hiddenByObject(even.points, wall, odd_cameras, 3);
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    (hidden[i] ? r.hidden : r.other) += 1;
    (hidden[i] ? r.hidden_changed : r.other_changed) += change.reference_changed[i] ? 1 : 0;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

double loadAverage() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

}  // namespace volchange::dense_checks
