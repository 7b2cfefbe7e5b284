#include "synthetic_site.h"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace volchange::test {

namespace {

struct Box {
  double x0, y0, x1, y1, height;
  bool demolished;
};

// Two large buildings come down; three smaller ones and an L-shaped wall stay and anchor the fit.
const Box kBoxes[] = {
    {-22, -20, -2, -4, 12, true}, {4, 6, 24, 24, 15, true}, {8, -22, 16, -12, 7, false},
    {-24, 8, -14, 22, 9, false},  {-6, 12, 0, 18, 5, false}, {18, -6, 26, -2, 4, false},
};

double groundHeight(double x, double y, double a) { return a * std::sin(x / 7.0) * std::cos(y / 9.0); }
// A rubble heap over a demolished footprint: a smooth dome 3 m high.
double rubbleHeight(const Box& b, double x, double y) {
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  const double rx = 0.5 * (b.x1 - b.x0), ry = 0.5 * (b.y1 - b.y0);
  const double u = (x - cx) / rx, v = (y - cy) / ry;
  const double r2 = u * u + v * v;
  return r2 < 1.0 ? 3.0 * (1.0 - r2) : 0.0;
}

}  // namespace

Site makeSite(const SiteOptions& o) {
  std::mt19937 rng(o.seed + (o.demolished ? 1000u : 0u));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, o.noise);
  Site site;
  site.cloud.shift = o.origin;
  auto add = [&](Eigen::Vector3d p, const Eigen::Vector3d& n, bool changed) {
    p += noise(rng) * n;
    site.cloud.points.push_back(p.cast<float>());
    site.changed.push_back(changed);
  };
  const double per_m2 = 1.0 / (o.spacing * o.spacing);
  auto count = [&](double area) { return std::size_t(std::llround(area * per_m2)); };
  auto inside = [&](const Box& b, double x, double y, double margin) {
    return x > b.x0 - margin && x < b.x1 + margin && y > b.y0 - margin && y < b.y1 + margin;
  };

  const double h = 0.5 * o.size;
  for (std::size_t k = 0, n = count(o.size * o.size); k < n; ++k) {
    const double x = -h + o.size * uni(rng), y = -h + o.size * uni(rng);
    bool covered = false, changed = false;
    double z = groundHeight(x, y, o.undulation);
    if (o.buildings)
      for (const Box& b : kBoxes) {
        if (!inside(b, x, y, 0.0)) continue;
        if (!b.demolished || !o.demolished) covered = true;  // under a standing building
        if (b.demolished && o.demolished) z += rubbleHeight(b, x, y);
        changed = b.demolished;
      }
    if (covered) continue;
    // Ground next to a demolished building is also where its walls stood: the detector's cells see it.
    add({x, y, z}, Eigen::Vector3d::UnitZ(), changed);
  }
  if (!o.buildings) return site;
  for (const Box& b : kBoxes) {
    if (b.demolished && o.demolished) continue;
    const double base = groundHeight(0.5 * (b.x0 + b.x1), 0.5 * (b.y0 + b.y1), o.undulation);
    const double top = base + b.height;
    const double w = b.x1 - b.x0, d = b.y1 - b.y0;
    for (std::size_t k = 0, n = count(w * d); k < n; ++k)
      add({b.x0 + w * uni(rng), b.y0 + d * uni(rng), top}, Eigen::Vector3d::UnitZ(), b.demolished);
    const double perimeter = 2.0 * (w + d);
    for (std::size_t k = 0, n = count(perimeter * b.height); k < n; ++k) {
      double s = perimeter * uni(rng);
      const double z = base + b.height * uni(rng);
      if (s < w) add({b.x0 + s, b.y0, z}, -Eigen::Vector3d::UnitY(), b.demolished);
      else if ((s -= w) < d) add({b.x1, b.y0 + s, z}, Eigen::Vector3d::UnitX(), b.demolished);
      else if ((s -= d) < w) add({b.x1 - s, b.y1, z}, Eigen::Vector3d::UnitY(), b.demolished);
      else add({b.x0, b.y1 - (s - w), z}, -Eigen::Vector3d::UnitX(), b.demolished);
    }
  }
  return site;
}

void transformGlobal(PointCloud& cloud, const registration::SimilarityTransform& t) {
  for (auto& p : cloud.points) {
    const Eigen::Vector3d g = p.cast<double>() + cloud.shift;
    const Eigen::Vector3d y = t.scale * (t.rotation * g) + t.translation;
    p = (y - cloud.shift).cast<float>();
  }
}

registration::SimilarityTransform displacement(const Eigen::Vector3d& centre, const Eigen::Vector3d& translation,
                                               double roll, double pitch, double yaw, double scale) {
  registration::SimilarityTransform t;
  t.scale = scale;
  t.rotation = registration::SimilarityTransform::rotationFromEulerDegrees(roll, pitch, yaw);
  // x' = c + s R (x - c) + translation
  t.translation = centre + translation - scale * (t.rotation * centre);
  return t;
}

TransformError compare(const registration::SimilarityTransform& estimate, const registration::SimilarityTransform& truth,
                       const Eigen::Vector3d& centre) {
  TransformError e;
  e.translation = (estimate(centre) - truth(centre)).norm();
  e.rotation_degrees =
      Eigen::AngleAxisd(Eigen::Quaterniond(estimate.rotation * truth.rotation.transpose())).angle() * 180.0 / M_PI;
  e.scale = std::abs(estimate.scale - truth.scale);
  return e;
}

}  // namespace volchange::test
