#include "line_of_sight.h"

#include "grid_neighbours.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>

namespace volchange::detail {

namespace {

const ScalarField* firstOf(const PointCloud& cloud, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const ScalarField* f = cloud.field(n)) return f;
  return nullptr;
}

// Pairs on one surface whose normals are compared; a few thousand tell 0.5 from 0.9 many times over.
constexpr std::size_t kSamples = 4000;
// Neighbours whose normals are this near parallel or antiparallel lie on one surface (not across an edge).
constexpr float kSameSurface = 0.8f;

}  // namespace

SightFromNormals sightFromNormals(const PointCloud& cloud, float radius, bool force) {
  SightFromNormals out;
  const ScalarField* nx = firstOf(cloud, {"nx", "normal_x"});
  const ScalarField* ny = firstOf(cloud, {"ny", "normal_y"});
  const ScalarField* nz = firstOf(cloud, {"nz", "normal_z"});
  if (!nx || !ny || !nz) {
    out.why = "no normals";
    return out;
  }
  std::vector<Eigen::Vector3f> sight(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f n(static_cast<float>(nx->values[i]), static_cast<float>(ny->values[i]),
                            static_cast<float>(nz->values[i]));
    const float length = n.norm();
    if (!std::isfinite(length) || length < 1e-6f) {
      out.why = "a normal is zero or not finite";
      return out;
    }
    sight[i] = n / length;
  }
  if (cloud.size() >= 2) {
    const std::size_t stride = std::max<std::size_t>(1, cloud.size() / kSamples);
    std::vector<std::uint32_t> queries;
    for (std::size_t i = 0; i < cloud.size(); i += stride) queries.push_back(static_cast<std::uint32_t>(i));
    const GridNeighbours grid(cloud.points, radius);
    const std::vector<Neighbour> nearest = grid.nearestOf(queries, 2, 1);
    std::size_t agree = 0;
    for (std::size_t r = 0; r < queries.size(); ++r) {
      // Entries 2r and 2r + 1: the point itself and its nearest other point (in either order when
      // they coincide).
      const Neighbour& q = nearest[2 * r + 1].index == queries[r] ? nearest[2 * r] : nearest[2 * r + 1];
      if (q.d2 > radius * radius) continue;
      const float dot = sight[queries[r]].dot(sight[q.index]);
      if (std::abs(dot) < kSameSurface) continue;
      ++out.sampled;
      agree += dot > 0.0f ? 1 : 0;
    }
    out.agreeing = out.sampled ? static_cast<double>(agree) / static_cast<double>(out.sampled) : 0.0;
  }
  char line[200];
  if (!force && (out.sampled < 100 || out.agreeing < kOrientedShare)) {
    std::snprintf(line, sizeof line,
                  "normals not oriented: %.0f%% of %zu neighbour pairs on one side, %.0f%% needed",
                  100.0 * out.agreeing, out.sampled, 100.0 * kOrientedShare);
    out.why = line;
    return out;
  }
  std::snprintf(line, sizeof line, "%.0f%% of %zu neighbour pairs on one side%s", 100.0 * out.agreeing,
                out.sampled, force ? ", as asked" : "");
  out.why = line;
  out.sight = std::move(sight);
  return out;
}

FacingAxis facingAxis(const PointColumns& columns, const std::vector<Eigen::Vector3f>& points, float radius) {
  FacingAxis out;
  if (points.empty()) return out;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kSamples);
  Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < points.size(); i += stride) {
    const auto surface = columns.surfaceNear(points[i], radius);
    if (surface.planar) tensor += (surface.normal.cast<double>() * surface.normal.cast<double>().transpose());
  }
  if (tensor.trace() <= 0.0) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
  eigen.computeDirect(tensor);
  out.axis = eigen.eigenvectors().col(2).cast<float>();
  out.share = eigen.eigenvalues()(2) / tensor.trace();
  return out;
}

}  // namespace volchange::detail
