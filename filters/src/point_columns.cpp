#include "point_columns.h"

#include "plane_from_moments.h"
#include "radix_sort.h"

#include <algorithm>
#include <limits>
#include <cmath>

namespace volchange::detail {

namespace {
/// Set bits of \p v. __builtin_popcountll calls into libgcc without -mpopcnt (2% of a large run).
int bitCount(std::uint64_t v) {
  v = v - ((v >> 1) & 0x5555555555555555ull);
  v = (v & 0x3333333333333333ull) + ((v >> 2) & 0x3333333333333333ull);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return static_cast<int>((v * 0x0101010101010101ull) >> 56);
}
}  // namespace

PointColumns::PointColumns(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& origin, float cell,
                           std::int32_t cells)
    : origin_(origin),
      inverse_cell_(1.0f / cell),
      cells_(cells),
      cell_(1.0 / static_cast<double>(inverse_cell_)),
      // Above the float rounding of a point's column, (x - origin) * inverse_cell_ (a few ulps of
      // cells_), and of the offsets from a query (a few ulps of the coordinates).
      margin_(1e-6 * (cells_ * cell_ + origin.cwiseAbs().maxCoeff())) {
  // Column key (cx << 16 | cy) over the point's index in one word: half the memory of a KeyedIndex,
  // and the sort, stable, keeps equal columns in input order.
  std::vector<std::uint64_t> records(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::uint64_t cx = static_cast<std::uint32_t>(cellOf(points[i].x(), 0));
    const std::uint64_t cy = static_cast<std::uint32_t>(cellOf(points[i].y(), 1));
    records[i] = (((cx << 16) | cy) << 32) | i;
  }
  radixSortBy(records, 32, [](std::uint64_t r) { return r >> 32; });
  points_.resize(points.size());
  std::vector<std::uint32_t> keys;  // the occupied columns, cx << 16 | cy, in order
  for (std::size_t i = 0; i < records.size(); ++i) {
    const std::uint32_t key = static_cast<std::uint32_t>(records[i] >> 32);
    if (i == 0 || key != keys.back()) {
      keys.push_back(key);
      column_begin_.push_back(static_cast<std::uint32_t>(i));
    }
    points_[i] = points[records[i] & 0xFFFFFFFFu];
    highest_ = std::max(highest_, points_[i].z());
  }
  column_begin_.push_back(static_cast<std::uint32_t>(points_.size()));
  // Ties in height keep input order (stable), so the layout is the same on every run. A column holds a
  // few tens of points: insertion sort, where std::stable_sort allocated a buffer for every column.
  for (std::size_t c = 0; c + 1 < column_begin_.size(); ++c) {
    Eigen::Vector3f* begin = points_.data() + column_begin_[c];
    Eigen::Vector3f* end = points_.data() + column_begin_[c + 1];
    if (end - begin > 64) {
      std::stable_sort(begin, end, [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() < b.z(); });
      continue;
    }
    for (Eigen::Vector3f* i = begin + 1; i < end; ++i) {
      const Eigen::Vector3f v = *i;
      Eigen::Vector3f* j = i;
      for (; j > begin && v.z() < (j - 1)->z(); --j) *j = *(j - 1);
      *j = v;
    }
  }

  if (keys.empty()) return;
  std::int32_t x1 = 0, y1 = 0;
  x0_ = y0_ = cells_;
  for (const std::uint32_t k : keys) {
    const std::int32_t x = static_cast<std::int32_t>(k >> 16), y = static_cast<std::int32_t>(k & 0xFFFF);
    x0_ = std::min(x0_, x), x1 = std::max(x1, x);
    y0_ = std::min(y0_, y), y1 = std::max(y1, y);
  }
  width_ = x1 - x0_ + 1;
  height_ = y1 - y0_ + 1;
  occupied_.assign((static_cast<std::size_t>(width_) * height_ + 63) / 64, 0);
  for (const std::uint32_t k : keys) {
    const std::size_t bit = bitOf(static_cast<std::int32_t>(k >> 16), static_cast<std::int32_t>(k & 0xFFFF));
    occupied_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
  }
  occupied_before_.resize(occupied_.size());
  std::uint32_t before = 0;
  for (std::size_t w = 0; w < occupied_.size(); ++w) {
    occupied_before_[w] = before;
    before += static_cast<std::uint32_t>(bitCount(occupied_[w]));
  }
}

inline std::size_t PointColumns::bitOf(std::int32_t cx, std::int32_t cy) const {
  return static_cast<std::size_t>(cx - x0_) * static_cast<std::size_t>(height_) + static_cast<std::size_t>(cy - y0_);
}

inline std::size_t PointColumns::occupiedBefore(std::size_t bit) const {
  const std::uint64_t lower = (std::uint64_t{1} << (bit & 63)) - 1;
  return occupied_before_[bit >> 6] + static_cast<std::size_t>(bitCount(occupied_[bit >> 6] & lower));
}


std::pair<std::size_t, std::size_t> PointColumns::column(std::int32_t cx, std::int32_t cy) const {
  if (cx < x0_ || cy < y0_ || cx >= x0_ + width_ || cy >= y0_ + height_) return {0, 0};
  const std::size_t bit = bitOf(cx, cy);
  if (!((occupied_[bit >> 6] >> (bit & 63)) & 1)) return {0, 0};
  const std::size_t c = occupiedBefore(bit);
  return {column_begin_[c], column_begin_[c + 1]};
}

template <typename Visit>
bool PointColumns::forColumnsOfRow(std::int32_t x, std::int32_t y_low, std::int32_t y_high, Visit&& visit) const {
  y_low = std::max(y_low, y0_);
  y_high = std::min(y_high, y0_ + height_ - 1);
  if (x < x0_ || x >= x0_ + width_ || y_low > y_high) return true;
  const std::size_t first = bitOf(x, y_low), last = bitOf(x, y_high);
  // The occupied columns of the row come one after another in column_begin_.
  std::size_t c = occupiedBefore(first);
  for (std::size_t w = first >> 6; w <= last >> 6; ++w) {
    std::uint64_t bits = occupied_[w];
    if (w == first >> 6) bits &= ~std::uint64_t{0} << (first & 63);
    if (w == last >> 6 && (last & 63) != 63) bits &= (std::uint64_t{2} << (last & 63)) - 1;
    for (; bits != 0; bits &= bits - 1, ++c)
      if (!visit(column_begin_[c], column_begin_[c + 1])) return false;
  }
  return true;
}

inline double PointColumns::gapAlong(float v, std::int32_t c, int axis) const {
  // The edge columns reach out to infinity: cellOf clamps what lies beyond them into them.
  const double low = c == 0 ? -std::numeric_limits<double>::infinity() : origin_[axis] + c * cell_;
  const double high = c == cells_ - 1 ? std::numeric_limits<double>::infinity() : origin_[axis] + (c + 1) * cell_;
  return std::max({low - v, v - high, 0.0});
}

template <typename Visit>
void PointColumns::forColumnsAround(const Eigen::Vector3f& p, float radius, Visit&& visit) const {
  const std::int32_t reach = static_cast<std::int32_t>(std::ceil(radius * inverse_cell_));
  const std::int32_t cx = cellOf(p.x(), 0), cy = cellOf(p.y(), 1);
  const double within = radius + margin_;
  for (std::int32_t x = std::max(0, cx - reach); x <= std::min(cells_ - 1, cx + reach); ++x) {
    const double gap = gapAlong(p.x(), x, 0);
    if (gap > within) continue;
    const double half = std::sqrt(within * within - gap * gap);
    const auto cell = [&](double y) {
      return static_cast<std::int32_t>(
          std::clamp((y - origin_.y()) / cell_, 0.0, static_cast<double>(cells_ - 1)));  // truncated: see cellOf
    };
    if (!forColumnsOfRow(x, std::max(cy - reach, cell(p.y() - half)), std::min(cy + reach, cell(p.y() + half)), visit))
      return;
  }
}

namespace {
const Eigen::Vector3f* lowerByHeight(const Eigen::Vector3f* begin, const Eigen::Vector3f* end, float z) {
  return std::lower_bound(begin, end, z, [](const Eigen::Vector3f& p, float v) { return p.z() < v; });
}
/// The first point of [begin, end) with height in [z_low, z_high], or where none is, a point over z_high
/// or end. Most columns a search visits lie wholly above or below its band (a walk over a removed roof,
/// the ground under a query on a wall), and a column's lowest and highest points say so without the
/// binary search.
const Eigen::Vector3f* firstInBand(const Eigen::Vector3f* begin, const Eigen::Vector3f* end, float z_low, float z_high) {
  if (begin == end || (end - 1)->z() < z_low || begin->z() > z_high) return end;
  return begin->z() >= z_low ? begin : lowerByHeight(begin, end, z_low);
}
}  // namespace

PointColumns::Nearest PointColumns::nearestPoint(const Eigen::Vector3f& p, float max_distance) const {
  float best2 = max_distance * max_distance;
  const Eigen::Vector3f* best = nullptr;
  const auto search = [&](float radius) {
    forColumnsAround(p, radius, [&](std::size_t b, std::size_t e) {
      const Eigen::Vector3f* first = firstInBand(points_.data() + b, points_.data() + e, p.z() - radius, p.z() + radius);
      for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= p.z() + radius; ++q) {
        const float d2 = (*q - p).squaredNorm();
        if (d2 < best2) best2 = d2, best = q;
      }
      return true;
    });
  };
  // Within one column first, where the nearest point mostly is: found there, no nearer one lies
  // farther out, and the wide search (max_distance is a leaf, a few columns) is not needed.
  const float near = std::min(max_distance, 1.0f / inverse_cell_);
  search(near);
  if (best2 > near * near) search(max_distance);
  Nearest nearest;
  nearest.distance = std::sqrt(best2);
  if (best) nearest.found = true, nearest.point = *best;
  return nearest;
}

bool PointColumns::hasPointWithin(const Eigen::Vector3f& p, float radius) const {
  const float r2 = radius * radius;
  bool found = false;
  const auto search = [&](std::size_t b, std::size_t e) {
    const Eigen::Vector3f* first = firstInBand(points_.data() + b, points_.data() + e, p.z() - radius, p.z() + radius);
    for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= p.z() + radius; ++q)
      if ((*q - p).squaredNorm() <= r2) return !(found = true);
    return true;
  };
  // p's own column first: where a surface passes, the answer is mostly there.
  const auto [own_begin, own_end] = column(cellOf(p.x(), 0), cellOf(p.y(), 1));
  if (!search(own_begin, own_end)) return true;
  forColumnsAround(p, radius, [&](std::size_t b, std::size_t e) { return (b == own_begin && e == own_end) || search(b, e); });
  return found;
}

bool PointColumns::hasPointNearSteps(const Eigen::Vector3f& start, const Eigen::Vector3f& direction, float spacing,
                                     int steps, float radius) const {
  if (steps <= 0) return false;
  struct Step {
    Eigen::Vector3f centre;
    float z_low, z_high;  // hasPointWithin's height band about the centre
    std::int32_t cx, cy;
  };
  // One buffer a thread: the walks are many and short, their allocation a tenth of their cost.
  thread_local std::vector<Step> walk;
  walk.resize(static_cast<std::size_t>(steps));
  for (int i = 0; i < steps; ++i) {
    Step& s = walk[static_cast<std::size_t>(i)];
    s.centre = start + direction * (spacing * static_cast<float>(i + 1));
    s.z_low = s.centre.z() - radius, s.z_high = s.centre.z() + radius;
    s.cx = cellOf(s.centre.x(), 0), s.cy = cellOf(s.centre.y(), 1);
  }
  const std::int32_t reach = static_cast<std::int32_t>(std::ceil(radius * inverse_cell_));
  const float r2 = radius * radius;
  // Positions along the walk in steps, and how many steps a radius spans.
  const float step_length = spacing * direction.norm();
  const float per_step = 1.0f / (spacing * direction.squaredNorm());
  const float reach_steps = radius / step_length;
  // Along a line every coordinate of the centres, and so their columns and bands, runs one way: the
  // steps whose square of columns takes in row x are a run of them, and their bounds those of its ends.
  // The rows come in the walk's direction, so both ends of the run only move on.
  const bool rising = direction.x() >= 0.0f;
  auto first = walk.begin(), last = walk.begin();
  const auto row = [&](std::int32_t x) {
    while (first != walk.end() && (rising ? first->cx < x - reach : first->cx > x + reach)) ++first;
    if (last < first) last = first;
    while (last != walk.end() && (rising ? last->cx <= x + reach : last->cx >= x - reach)) ++last;
    if (first == last) return true;
    const Step& a = *first;
    const Step& b = *(last - 1);
    const float z_low = std::min(a.z_low, b.z_low), z_high = std::max(a.z_high, b.z_high);
    const std::ptrdiff_t run_first = first - walk.begin(), run_last = last - walk.begin();
    return forColumnsOfRow(x, std::min(a.cy, b.cy) - reach, std::max(a.cy, b.cy) + reach, [&](std::size_t cb, std::size_t ce) {
      const Eigen::Vector3f* end = points_.data() + ce;
      for (const Eigen::Vector3f* q = firstInBand(points_.data() + cb, end, z_low, z_high); q != end && q->z() <= z_high; ++q) {
        // A centre within radius of q lies within radius of q's position along the walk: only the few
        // steps about that position can hold q (one more each side covers the rounding), where testing
        // the whole run made a long walk's cost grow with the square of its steps.
        const float along = (*q - start).dot(direction) * per_step - 1.0f;
        // (Truncation for floor and ceil: a step more or less each side, and none before the start.)
        const std::ptrdiff_t from = std::max(run_first, static_cast<std::ptrdiff_t>(along - reach_steps) - 1);
        const std::ptrdiff_t to = std::min(run_last, static_cast<std::ptrdiff_t>(along + reach_steps) + 3);
        for (std::ptrdiff_t i = from; i < to; ++i) {  // hasPointWithin's test about each step's centre, bit for bit
          const Step& s = walk[static_cast<std::size_t>(i)];
          if (q->z() >= s.z_low && q->z() <= s.z_high && (*q - s.centre).squaredNorm() <= r2) return false;
        }
      }
      return true;
    });
  };
  // Nearest the start first: where the surface goes on, it mostly does at the first steps.
  const std::int32_t x_begin = std::max(0, std::min(walk.front().cx, walk.back().cx) - reach);
  const std::int32_t x_end = std::min(cells_ - 1, std::max(walk.front().cx, walk.back().cx) + reach);
  if (rising) {
    for (std::int32_t x = x_begin; x <= x_end; ++x)
      if (!row(x)) return true;
  } else {
    for (std::int32_t x = x_end; x >= x_begin; --x)
      if (!row(x)) return true;
  }
  return false;
}

PointColumns::LocalSurface PointColumns::fitSurface(const Eigen::Vector3f& p, float radius, float z_low, float z_high,
                                                    bool sphere, float inner, float trim) const {
  const float r2 = radius * radius, inner2 = inner * inner;
  LocalSurface surface;
  // Moments about p: well conditioned, the offsets are small.
  const auto gather = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double band) {
    PointMoments moments;
    forColumnsAround(p, radius, [&](std::size_t b, std::size_t e) {
      const Eigen::Vector3f* first = firstInBand(points_.data() + b, points_.data() + e, z_low, z_high);
      for (const Eigen::Vector3f* q = first; q != points_.data() + e && q->z() <= z_high; ++q) {
        const Eigen::Vector3f d = *q - p;
        const float d2 = sphere ? d.squaredNorm() : d.head<2>().squaredNorm();
        if (d2 > r2 || d2 < inner2) continue;
        if (band > 0.0 && std::abs((d.cast<double>() - centre).dot(normal)) > band) continue;
        moments.add(d.x(), d.y(), d.z());
      }
      return true;
    });
    return moments;
  };
  PointMoments moments = gather(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.0);
  if (moments.n < kMinPlanePoints) {
    surface.points = moments.n;
    return surface;
  }
  Eigen::Vector3d mean = moments.mean();
  PlaneFromMoments plane = planeFromCovariance(moments.covariance());
  if (trim > 0.0f) {
    moments = gather(mean, plane.normal, trim);
    if (moments.n < kMinPlanePoints) {
      surface.points = moments.n;
      return surface;
    }
    mean = moments.mean();
    plane = planeFromCovariance(moments.covariance());
  }
  surface.points = moments.n;
  surface.planar = plane.spread(0) <= kPlanarity * plane.spread(1);
  surface.spread = plane.spread.cast<float>();
  surface.normal = plane.normal.cast<float>();
  // p is the origin of the offsets: its distance to the plane through the mean.
  surface.distance = static_cast<float>(-mean.dot(plane.normal));
  return surface;
}

PointColumns::LocalSurface PointColumns::surfaceNear(const Eigen::Vector3f& p, float radius) const {
  return fitSurface(p, radius, p.z() - radius, p.z() + radius, true);
}

PointColumns::LocalSurface PointColumns::surfaceInCylinder(const Eigen::Vector3f& p, float radius, float z_low,
                                                           float z_high) const {
  return fitSurface(p, radius, z_low, z_high, false);
}

PointColumns::LocalSurface PointColumns::surfaceAround(const Eigen::Vector3f& p, float inner, float radius) const {
  return fitSurface(p, radius, p.z() - radius, p.z() + radius, true, inner);
}

PointColumns::LocalSurface PointColumns::surfaceAroundTrimmed(const Eigen::Vector3f& p, float inner, float radius,
                                                              float band) const {
  return fitSurface(p, radius, p.z() - radius, p.z() + radius, true, inner, band);
}

float PointColumns::lowestAbove(const Eigen::Vector3f& p, float radius, float z) const {
  float lowest = std::numeric_limits<float>::infinity();
  const float r2 = radius * radius;
  forColumnsAround(p, radius, [&](std::size_t b, std::size_t e) {
    for (const Eigen::Vector3f* q = firstInBand(points_.data() + b, points_.data() + e, z, lowest);
         q != points_.data() + e && q->z() < lowest; ++q)
      if (q->z() > z && (*q - p).head<2>().squaredNorm() <= r2) lowest = q->z();
    return true;
  });
  return lowest;
}

float PointColumns::highestBelow(const Eigen::Vector3f& p, float radius, float z) const {
  float highest = -std::numeric_limits<float>::infinity();
  const float r2 = radius * radius;
  forColumnsAround(p, radius, [&](std::size_t b, std::size_t e) {
    const Eigen::Vector3f* begin = points_.data() + b;
    if (begin->z() >= z) return true;
    for (const Eigen::Vector3f* q = lowerByHeight(begin, points_.data() + e, z); q != begin && (q - 1)->z() > highest;) {
      --q;
      if ((*q - p).head<2>().squaredNorm() <= r2) highest = q->z();
    }
    return true;
  });
  return highest;
}

PointColumns::LocalSurface PointColumns::firstSurfaceBelow(const Eigen::Vector3f& p, float radius) const {
  const float highest = highestBelow(p, radius, p.z() - radius);
  if (!std::isfinite(highest)) return {};
  return fitSurface(p, radius, highest - 2 * radius, highest, false);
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

bool PointColumns::anyInHeightRangeAlong(std::int32_t cx, std::int32_t cy, int dx, int dy, int columns, float z_low,
                                         float z_high) const {
  // The steps that stay in the occupied rectangle, then the bit stepped by a fixed stride: a column's
  // place without its bounds and its bit index computed anew, the bits before it counted only where
  // it holds points.
  int first = 1, last = columns;
  const auto keepIn = [&](std::int32_t c, int d, std::int32_t low, std::int32_t size) {
    if (d == 0) {
      if (c < low || c >= low + size) last = 0;
      return;
    }
    // low <= c + d i < low + size, d = +-1
    const int a = d > 0 ? low - c : c - (low + size - 1), b = d > 0 ? low + size - 1 - c : c - low;
    first = std::max(first, a), last = std::min(last, b);
  };
  keepIn(cx, dx, x0_, width_);
  keepIn(cy, dy, y0_, height_);
  if (first > last) return false;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(dx) * height_ + dy;
  std::size_t bit = bitOf(cx + dx * first, cy + dy * first);
  for (int i = first; i <= last; ++i, bit = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(bit) + stride)) {
    if (!((occupied_[bit >> 6] >> (bit & 63)) & 1)) continue;
    const std::size_t c = occupiedBefore(bit);
    const Eigen::Vector3f* end = points_.data() + column_begin_[c + 1];
    const Eigen::Vector3f* q = firstInBand(points_.data() + column_begin_[c], end, z_low, z_high);
    if (q != end && q->z() <= z_high) return true;
  }
  return false;
}

}  // namespace volchange::detail
