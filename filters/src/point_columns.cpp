#include "point_columns.h"

#include "radix_sort.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <cmath>

namespace volchange::detail {

PointColumns::PointColumns(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin, float cell,
                           std::int32_t cells)
    : origin_(origin), inverse_cell_(1.0f / cell), cells_(cells) {
  std::vector<KeyedIndex> records(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint32_t cx = static_cast<std::uint32_t>(cellOf(points[i].x(), 0));
    const std::uint32_t cy = static_cast<std::uint32_t>(cellOf(points[i].y(), 1));
    records[i] = {(std::uint64_t{cx} << 16) | cy, static_cast<std::uint32_t>(i)};
  }
  radixSort(records, 32);
  points_.resize(points.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (i == 0 || records[i].key != records[i - 1].key) {
      column_keys_.push_back(static_cast<std::uint32_t>(records[i].key));
      column_begin_.push_back(static_cast<std::uint32_t>(i));
    }
    points_[i] = points[records[i].index];
  }
  column_begin_.push_back(static_cast<std::uint32_t>(points_.size()));
  // Ties in height keep input order (stable), so the layout is the same on every run.
  for (std::size_t c = 0; c + 1 < column_begin_.size(); ++c)
    std::stable_sort(points_.begin() + column_begin_[c], points_.begin() + column_begin_[c + 1],
                     [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
}

std::int32_t PointColumns::cellOf(float coordinate, int axis) const {
  const float c = std::floor((coordinate - origin_[axis]) * inverse_cell_);
  return static_cast<std::int32_t>(std::clamp(c, 0.0f, static_cast<float>(cells_ - 1)));
}

std::pair<std::size_t, std::size_t> PointColumns::column(std::int32_t cx, std::int32_t cy) const {
  if (cx < 0 || cy < 0 || cx >= cells_ || cy >= cells_) return {0, 0};
  const std::uint32_t key = (static_cast<std::uint32_t>(cx) << 16) | static_cast<std::uint32_t>(cy);
  const auto it = std::lower_bound(column_keys_.begin(), column_keys_.end(), key);
  if (it == column_keys_.end() || *it != key) return {0, 0};
  const std::size_t c = static_cast<std::size_t>(it - column_keys_.begin());
  return {column_begin_[c], column_begin_[c + 1]};
}

template <typename Visit>
void PointColumns::forColumnsAround(const Eigen::Vector3f& p, int reach, Visit&& visit) const {
  const std::int32_t cx = cellOf(p.x(), 0), cy = cellOf(p.y(), 1);
  const std::uint32_t y_low = static_cast<std::uint32_t>(std::max(0, cy - reach));
  const std::uint32_t y_high = static_cast<std::uint32_t>(std::min(cells_ - 1, cy + reach));
  for (std::int32_t x = std::max(0, cx - reach); x <= std::min(cells_ - 1, cx + reach); ++x) {
    const std::uint32_t row = static_cast<std::uint32_t>(x) << 16;
    for (auto it = std::lower_bound(column_keys_.begin(), column_keys_.end(), row | y_low);
         it != column_keys_.end() && *it <= (row | y_high); ++it) {
      const std::size_t c = static_cast<std::size_t>(it - column_keys_.begin());
      if (!visit(column_begin_[c], column_begin_[c + 1])) return;
    }
  }
}

namespace {
const Eigen::Vector3f* lowerByHeight(const Eigen::Vector3f* begin, const Eigen::Vector3f* end, float z) {
  return std::lower_bound(begin, end, z, [](const Eigen::Vector3f& p, float v) { return p.z() < v; });
}
}  // namespace

float PointColumns::nearestDistance(const Eigen::Vector3f& p, float max_distance) const {
  float best2 = max_distance * max_distance;
  forColumnsAround(p, static_cast<int>(std::ceil(max_distance * inverse_cell_)), [&](std::size_t b, std::size_t e) {
    const Eigen::Vector3f* first = lowerByHeight(points_.data() + b, points_.data() + e, p.z() - max_distance);
    for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= p.z() + max_distance; ++q)
      best2 = std::min(best2, (*q - p).squaredNorm());
    return true;
  });
  return std::sqrt(best2);
}

bool PointColumns::hasPointWithin(const Eigen::Vector3f& p, float radius) const {
  const float r2 = radius * radius;
  bool found = false;
  const auto search = [&](std::size_t b, std::size_t e) {
    const Eigen::Vector3f* first = lowerByHeight(points_.data() + b, points_.data() + e, p.z() - radius);
    for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= p.z() + radius; ++q)
      if ((*q - p).squaredNorm() <= r2) return !(found = true);
    return true;
  };
  // p's own column first: where a surface passes, the answer is mostly there.
  const auto [b, e] = column(cellOf(p.x(), 0), cellOf(p.y(), 1));
  if (!search(b, e)) return true;
  forColumnsAround(p, static_cast<int>(std::ceil(radius * inverse_cell_)), search);
  return found;
}

PointColumns::LocalSurface PointColumns::fitSurface(const Eigen::Vector3f& p, float radius, float z_low, float z_high,
                                                    bool sphere) const {
  const float r2 = radius * radius;
  LocalSurface surface;
  // Moments about p (well conditioned: the offsets are small).
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
  forColumnsAround(p, static_cast<int>(std::ceil(radius * inverse_cell_)), [&](std::size_t b, std::size_t e) {
    const Eigen::Vector3f* first = lowerByHeight(points_.data() + b, points_.data() + e, z_low);
    for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= z_high; ++q) {
      const Eigen::Vector3f d = *q - p;
      if ((sphere ? d.squaredNorm() : d.head<2>().squaredNorm()) > r2) continue;
      const Eigen::Vector3d dd = d.cast<double>();
      sum += dd;
      outer += dd * dd.transpose();
      ++surface.points;
    }
    return true;
  });
  if (surface.points < kMinPlanePoints) return surface;
  const double n = static_cast<double>(surface.points);
  const Eigen::Vector3d mean = sum / n;
  const Eigen::Matrix3d covariance = outer / n - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  surface.planar = values(0) <= kPlanarity * values(1);
  surface.spread = values.cast<float>();
  surface.normal = eigen.eigenvectors().col(0).cast<float>();
  // p is the origin of the offsets: its distance to the plane through the mean.
  surface.distance = static_cast<float>(-mean.dot(eigen.eigenvectors().col(0)));
  return surface;
}

PointColumns::LocalSurface PointColumns::surfaceNear(const Eigen::Vector3f& p, float radius) const {
  return fitSurface(p, radius, p.z() - radius, p.z() + radius, true);
}

float PointColumns::lowestAbove(const Eigen::Vector3f& p, float radius, float z) const {
  float lowest = std::numeric_limits<float>::infinity();
  const float r2 = radius * radius;
  forColumnsAround(p, static_cast<int>(std::ceil(radius * inverse_cell_)), [&](std::size_t b, std::size_t e) {
    for (const Eigen::Vector3f* q = lowerByHeight(points_.data() + b, points_.data() + e, z);
         q != points_.data() + e && q->z() < lowest; ++q)
      if (q->z() > z && (*q - p).head<2>().squaredNorm() <= r2) lowest = q->z();
    return true;
  });
  return lowest;
}

PointColumns::LocalSurface PointColumns::firstSurfaceAbove(const Eigen::Vector3f& p, float radius) const {
  const float lowest = lowestAbove(p, radius, p.z() + radius);
  if (!std::isfinite(lowest)) return {};
  return fitSurface(p, radius, lowest, lowest + 2 * radius, false);
}

PointColumns::HeightCounts PointColumns::countByHeight(std::int32_t cx, std::int32_t cy, float z, float band) const {
  HeightCounts counts;
  const auto [b, e] = column(cx, cy);
  if (b == e) return counts;
  const Eigen::Vector3f* begin = points_.data() + b;
  const Eigen::Vector3f* end = points_.data() + e;
  const Eigen::Vector3f* low = lowerByHeight(begin, end, z - band);
  const Eigen::Vector3f* high = std::upper_bound(low, end, z + band, [](float v, const Eigen::Vector3f& q) { return v < q.z(); });
  counts.below = static_cast<std::size_t>(low - begin);
  counts.level = static_cast<std::size_t>(high - low);
  counts.above = static_cast<std::size_t>(end - high);
  return counts;
}

bool PointColumns::anyInHeightRange(std::int32_t cx, std::int32_t cy, float z_low, float z_high) const {
  const auto [b, e] = column(cx, cy);
  if (b == e) return false;
  const Eigen::Vector3f* first = lowerByHeight(points_.data() + b, points_.data() + e, z_low);
  return first != points_.data() + e && first->z() <= z_high;
}

}  // namespace volchange::detail
