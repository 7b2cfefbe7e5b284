#include "synthetic_site.h"

#include <cmath>
#include <map>
#include <tuple>

namespace volchange::test {

void SiteSampler::add(PointCloud& cloud, const Eigen::Vector3d& p, const Eigen::Vector3d& normal, bool changed) {
  std::normal_distribution<double> noise(0.0, noise_);
  const Eigen::Vector3d q = p + (noise_ > 0 ? noise(rng_) : 0.0) * normal;
  cloud.points.push_back(q.cast<float>());
  changed_[&cloud].push_back(changed ? 1 : 0);
}

void SiteSampler::horizontal(PointCloud& cloud, Eigen::Vector2d min, Eigen::Vector2d max, double z, bool changed,
                             const std::function<bool(double, double)>& keep) {
  const Eigen::Vector2d size = max - min;
  const auto n = static_cast<long>(size.x() * size.y() / (spacing_ * spacing_));
  std::uniform_real_distribution<double> ux(min.x(), max.x()), uy(min.y(), max.y());
  for (long i = 0; i < n; ++i) {
    const double x = ux(rng_), y = uy(rng_);
    if (!keep || keep(x, y)) add(cloud, {x, y, z}, Eigen::Vector3d::UnitZ(), changed);
  }
}

void SiteSampler::wall(PointCloud& cloud, Eigen::Vector2d a, Eigen::Vector2d b, double z0, double z1, bool changed) {
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  const Eigen::Vector3d normal(d.y() / length, -d.x() / length, 0.0);
  const auto n = static_cast<long>(length * (z1 - z0) / (spacing_ * spacing_));
  std::uniform_real_distribution<double> ut(0.0, 1.0), uz(z0, z1);
  for (long i = 0; i < n; ++i) {
    const Eigen::Vector2d xy = a + ut(rng_) * d;
    add(cloud, {xy.x(), xy.y(), uz(rng_)}, normal, changed);
  }
}

void SiteSampler::box(PointCloud& cloud, Eigen::Vector2d min, Eigen::Vector2d max, double z0, double z1,
                      bool changed) {
  horizontal(cloud, min, max, z1, changed);
  wall(cloud, {min.x(), min.y()}, {max.x(), min.y()}, z0, z1, changed);
  wall(cloud, {max.x(), min.y()}, {max.x(), max.y()}, z0, z1, changed);
  wall(cloud, {max.x(), max.y()}, {min.x(), max.y()}, z0, z1, changed);
  wall(cloud, {min.x(), max.y()}, {min.x(), min.y()}, z0, z1, changed);
}

void SiteSampler::cone(PointCloud& cloud, Eigen::Vector2d centre, double r, double h, double z0, bool changed) {
  const double mantle = M_PI * r * std::hypot(r, h);
  const auto n = static_cast<long>(mantle / (spacing_ * spacing_));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (long i = 0; i < n; ++i) {
    const double rho = r * std::sqrt(u(rng_)), theta = 2.0 * M_PI * u(rng_);
    const Eigen::Vector3d p(centre.x() + rho * std::cos(theta), centre.y() + rho * std::sin(theta),
                            z0 + h * (1.0 - rho / r));
    add(cloud, p, Eigen::Vector3d(h * std::cos(theta), h * std::sin(theta), r).normalized(), changed);
  }
}

void SiteSampler::outliers(PointCloud& cloud, Eigen::Vector3d min, Eigen::Vector3d max, int count) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d t(u(rng_), u(rng_), u(rng_));
    cloud.points.push_back((min + t.cwiseProduct(max - min)).cast<float>());
    changed_[&cloud].push_back(0);
  }
}

VolumeFromChangedVoxels::Summary measureVolume(const SitePair& pair, const VolumeFromChangedVoxels::Options& options) {
  VolumeFromChangedVoxels volume;
  volume.setOptions(options);
  volume.setReferenceCloud(pair.reference);
  volume.setTargetCloud(pair.target);
  volume.setChangedVoxels(pair.voxels);
  return volume.compute();
}

}  // namespace volchange::test
