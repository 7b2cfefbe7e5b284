#include <volchange/registration/point_to_plane_accuracy.h>

#include "clouds/local_planes.h"
#include <volchange/common/parallel_for.h>
#include "clouds/point_search.h"

#include <volchange/common/error.h>
#include <volchange/registration/robust_point_to_plane_icp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace volchange::registration {

DistanceStatistics DistanceStatistics::of(std::vector<double> v) {
  DistanceStatistics s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  double sum = 0.0, sq = 0.0;
  for (double x : v) sum += x, sq += x * x;
  s.mean = sum / double(v.size());
  double var = 0.0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(var / double(v.size() - 1)) : 0.0;
  s.rms = std::sqrt(sq / double(v.size()));
  auto quantile = [&](double q) {
    const double pos = q * double(v.size() - 1);
    const std::size_t i = std::size_t(std::floor(pos));
    const double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
  };
  s.median = quantile(0.5);
  s.p95 = quantile(0.95);
  s.min = v.front();
  s.max = v.back();
  return s;
}

bool PointToPlaneAccuracy::Options::IsValid(std::string* error) const {
  if (neighbours < 3) {
    if (error) *error = "neighbours must be at least 3 (a plane needs three points)";
    return false;
  }
  if (!region.empty && !(region.min.array() <= region.max.array()).all()) {
    if (error) *error = "region: each minimum must not exceed its maximum";
    return false;
  }
  return true;
}

PointToPlaneAccuracy::Summary PointToPlaneAccuracy::compute() {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options_.IsValid(&why)) throw Error("accuracy: " + why);
  if (!cloud_ || !reference_) throw Error("accuracy: setInputCloud() and setReferenceCloud() must be called first");
  if (cloud_->empty()) throw Error("accuracy: the cloud is empty");
  if (reference_->size() < std::size_t(options_.neighbours))
    throw Error("accuracy: the reference has " + std::to_string(reference_->size()) + " points, fewer than the " +
                std::to_string(options_.neighbours) + " neighbours of a plane");
  Summary s;
  s.points = cloud_->size();

  // Everything in the reference's local frame.
  const Eigen::Vector3d to_reference = cloud_->shift - reference_->shift;
  std::vector<std::size_t> chosen;
  auto consider = [&](std::size_t i) {
    if (i >= cloud_->size()) throw Error("accuracy: index " + std::to_string(i) + " out of range");
    if (!options_.region.empty) {
      const Eigen::Vector3d g = cloud_->global(i);
      if ((g.array() < options_.region.min.array()).any() || (g.array() > options_.region.max.array()).any()) return;
    }
    chosen.push_back(i);
  };
  if (indices_.empty())
    for (std::size_t i = 0; i < cloud_->size(); ++i) consider(i);
  else
    for (std::size_t i : indices_) consider(i);
  s.outside = s.points - chosen.size();
  if (chosen.empty()) throw Error("accuracy: no point of the cloud lies in the region");
  std::vector<Eigen::Vector3f> points(chosen.size());
  for (std::size_t k = 0; k < chosen.size(); ++k)
    points[k] = (cloud_->points[chosen[k]].cast<double>() + to_reference).cast<float>();

  if (options_.remove_offset) {
    reportProgress(options_.progress, "removing the systematic offset", 0.0);
    RobustPointToPlaneIcp icp;
    icp.options().progress = options_.progress;
    icp.setReference(reference_->points);
    s.offset = icp.align(points, SimilarityTransform{}).transform;
    s.offset_removed = true;
    for (auto& p : points) p = s.offset(p.cast<double>()).cast<float>();
  }

  const std::vector<Eigen::Vector3f>& ref = reference_->points;
  const detail::PointSearch search(ref);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
  for (const auto& p : ref) c += p.cast<double>(), lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d viewpoint =
      c / double(ref.size()) + Eigen::Vector3d(0, 0, 10.0 * (hi - lo).cast<double>().norm() + 1.0);

  distances_.assign(cloud_->size(), std::numeric_limits<double>::quiet_NaN());
  reportProgress(options_.progress, "point-to-plane distances", 0.0);
  parallelForEach(points.size(), 512, 0, [&](std::size_t k) {
    std::vector<int> idx;
    std::vector<float> sq;
    search.nearestK(points[k], options_.neighbours, idx, sq);
    const detail::LocalPlane plane = detail::fitPlane(ref, idx);
    if (!plane.valid) return;
    const Eigen::Vector3d n = plane.normal.dot(viewpoint - plane.centroid) < 0.0 ? -plane.normal : plane.normal;
    distances_[chosen[k]] = n.dot(points[k].cast<double>() - plane.centroid);
  });
  std::vector<double> d, a;
  for (double x : distances_)
    if (std::isfinite(x)) d.push_back(x), a.push_back(std::abs(x));
  s.measured = d.size();
  s.signed_distance = DistanceStatistics::of(std::move(d));
  s.absolute_distance = DistanceStatistics::of(std::move(a));
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  reportProgress(options_.progress, "point-to-plane distances", 1.0);
  return s;
}

std::string PointToPlaneAccuracy::Summary::BriefReport() const {
  std::ostringstream s;
  s << "point-to-plane: " << measured << " points, mean " << signed_distance.mean << " m, std " << signed_distance.std
    << " m, rms " << signed_distance.rms << " m, |d| median " << absolute_distance.median << " m, p95 "
    << absolute_distance.p95 << " m";
  return s.str();
}

std::string PointToPlaneAccuracy::Summary::FullReport() const {
  std::ostringstream s;
  auto row = [&](const char* name, const DistanceStatistics& d) {
    s << "  " << name << " mean " << d.mean << ", std " << d.std << ", median " << d.median << ", p95 " << d.p95
      << ", rms " << d.rms << ", min " << d.min << ", max " << d.max << " (m)\n";
  };
  s << "Point-to-plane accuracy\n"
    << "  points              " << points << ", measured " << measured << ", outside region/indices " << outside << "\n";
  row("signed  ", signed_distance);
  row("absolute", absolute_distance);
  if (offset_removed) {
    const Eigen::Vector3d e = offset.eulerAnglesDegrees();
    s << "  offset removed      translation " << offset.translation.transpose() << " m, rotation " << e.transpose()
      << " deg\n";
  }
  s << "  time                " << seconds << " s\n";
  return s.str();
}

}  // namespace volchange::registration
