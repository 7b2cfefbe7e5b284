#include "date_surface.h"

#include "covered_points.h"
#include "median.h"
#include "nearest_in_plane.h"
#include "plane_from_moments.h"
#include <volchange/common/parallel_for.h>

#include <optional>

namespace volchange::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Area samples per cell side: enough for sub-leaf weights, bounded for very coarse cells.
constexpr int kMaxSamplesPerSide = 32;

}  // namespace

void DateSurface::classifyCells(const std::vector<std::pair<int, int>>& cells) {
  std::vector<std::uint8_t> wanted(points_.size(), 0);
  for (const auto& [ix, iy] : cells)
    if (const auto* b = bucket(ix, iy))
      for (std::uint32_t j : *b) wanted[j] = !judged_[j];
  classify(ascending(wanted));
}

void DateSurface::setSpacingFrom(const std::vector<std::pair<int, int>>& cells) {
  std::vector<double> counts;
  for (const auto& [ix, iy] : cells)
    if (const auto* b = bucket(ix, iy)) {
      const auto n = std::count_if(b->begin(), b->end(), [&](std::uint32_t j) { return surfacePoint(j); });
      if (n > 0) counts.push_back(static_cast<double>(n));
    }
  spacing_ = counts.empty() ? 0.0 : lattice_.s / std::sqrt(median(std::move(counts)));
}

int DateSurface::samplesPerSide(int ix, int iy, double hi) const {
  std::size_t n = 0;
  if (const auto* own = bucket(ix, iy))
    for (std::uint32_t j : *own) n += surfacePoint(j) && z(j) <= hi;
  const double per_side = std::max(2.0 * std::sqrt(static_cast<double>(n)), 2.0 * lattice_.s / leaf_);
  return std::clamp(static_cast<int>(std::ceil(per_side)), 2, kMaxSamplesPerSide);
}

WallCrossing DateSurface::wallsAround(int ix, int iy, int rings, double lo, double hi, double step) const {
  const double s = lattice_.s;
  WallCrossing walls(lattice_.x0 + (ix - rings) * s, lattice_.y0 + (iy - rings) * s, (2 * rings + 1) * s, step);
  for (int dy = -rings; dy <= rings; ++dy)
    for (int dx = -rings; dx <= rings; ++dx)
      if (const auto* b = bucket(ix + dx, iy + dy))
        for (std::uint32_t j : *b)
          if (vertical_[j] && !outlier_[j] && z(j) >= lo && z(j) <= hi) {
            const Eigen::Vector3f& p = points_[j];
            walls.addWallPoint(p.x(), p.y());
          }
  return walls;
}

void DateSurface::gather(const CellTable<double>& top_of, const CellTable<double>* before) {
  const std::size_t first = points_.size();
  std::vector<std::uint32_t> bucket_of_new;  // the bucket of each point gathered now
  std::vector<std::uint32_t> sizes(buckets_.size());
  for (std::size_t b = 0; b < buckets_.size(); ++b) sizes[b] = static_cast<std::uint32_t>(buckets_[b].size());
  for (std::size_t i = 0; i < cloud_->size(); ++i) {
    const auto& p = cloud_->points[i];
    const int ix = lattice_.ix(p.x()), iy = lattice_.iy(p.y());
    const double* top = top_of.findScreened(ix, iy);
    if (!top || p.z() > *top) continue;
    if (before)
      if (const double* gathered = before->findScreened(ix, iy); gathered && p.z() <= *gathered) continue;
    const auto [b, fresh] = bucket_of_.emplace(ix, iy, static_cast<std::uint32_t>(sizes.size()));
    if (fresh) sizes.push_back(0);
    ++sizes[*b];
    bucket_of_new.push_back(*b);
    points_.push_back(p);
  }
  if (before && points_.size() == first) return;
  // The buckets rebuilt with the new points after the old ones: each stays ascending.
  std::vector<std::uint32_t> points(points_.size());
  std::vector<std::uint32_t> fill(sizes.size());
  std::vector<Bucket> buckets(sizes.size());
  std::uint32_t start = 0;
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    const std::uint32_t* old_first = b < buckets_.size() ? buckets_[b].first : nullptr;
    const std::size_t old_size = b < buckets_.size() ? buckets_[b].size() : 0;
    std::copy(old_first, old_first + old_size, points.begin() + start);
    fill[b] = start + static_cast<std::uint32_t>(old_size);
    buckets[b] = {points.data() + start, points.data() + start + sizes[b]};
    start += sizes[b];
  }
  for (std::size_t j = first; j < points_.size(); ++j) points[fill[bucket_of_new[j - first]]++] = static_cast<std::uint32_t>(j);
  bucket_points_ = std::move(points);  // the buckets' pointers move with the storage
  buckets_ = std::move(buckets);
  const std::size_t n = points_.size();
  grid_ = GridNeighbours(grid_, points_, leaf_);
  for (auto* flags : {&outlier_, &vertical_, &off_surface_, &flagged_, &judged_}) flags->resize(n, 0);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> DateSurface::plane(const Neighbour* first, const Neighbour* last) const {
  // Moments of the offsets from the first point: one pass, well conditioned.
  const Eigen::Vector3d origin = points_[first->index].cast<double>();
  PointMoments moments;
  for (const auto* j = first; j != last; ++j) {
    const Eigen::Vector3d q = points_[j->index].cast<double>() - origin;
    moments.add(q.x(), q.y(), q.z());
  }
  return {planeFromCovariance(moments.covariance()).normal, origin + moments.mean()};
}

void DateSurface::classify(const std::vector<std::uint32_t>& judge) {
  const auto& options = options_;
  if (judge.empty()) return;
  const std::size_t k = static_cast<std::size_t>(std::min<int>(options.neighbours + 1, static_cast<int>(points_.size())));
  const std::vector<Neighbour> nearest = grid_.nearestOf(judge, static_cast<int>(k), options.threads);
  // The junction test reads the flags of every neighbour of a judged point.
  for (std::uint32_t j : judge) judged_[j] = 1;
  std::vector<std::uint8_t> unflagged(points_.size(), 0);
  for (const auto& q : nearest) unflagged[q.index] = !flagged_[q.index] && !judged_[q.index];
  const std::vector<std::uint32_t> flag_only = ascending(unflagged);
  const std::vector<Neighbour> flag_nearest = grid_.nearestOf(flag_only, static_cast<int>(k), options.threads);
  const std::vector<double> judged_distance = flag(judge, nearest, k);
  if (std::isnan(outlier_limit_)) {
    double sum = 0.0, sum2 = 0.0;
    std::size_t finite = 0;
    for (double d : judged_distance)
      if (std::isfinite(d)) sum += d, sum2 += d * d, ++finite;
    const double mu = finite ? sum / finite : 0.0, sigma = finite ? std::sqrt(std::max(0.0, sum2 / finite - mu * mu)) : 0.0;
    outlier_limit_ = finite ? mu + options.outlier_std_ratio * sigma : -std::numeric_limits<double>::infinity();
  }
  for (std::size_t r = 0; r < judge.size(); ++r) outlier_[judge[r]] = !(judged_distance[r] <= outlier_limit_);
  const std::vector<double> flag_distance = flag(flag_only, flag_nearest, k);
  for (std::size_t r = 0; r < flag_only.size(); ++r) outlier_[flag_only[r]] = !(flag_distance[r] <= outlier_limit_);

  constexpr std::size_t kChunk = 4096;
  parallelFor(judge.size(), kChunk, options.threads, [&](std::size_t first, std::size_t last) {
    std::vector<Neighbour> support;
    std::vector<double> residuals;
    for (std::size_t r = first; r < last; ++r) {
      const std::uint32_t j = judge[r];
      if (vertical_[j] || outlier_[j]) continue;
      support.clear();
      for (std::size_t a = 0; a < k; ++a) {
        const Neighbour& q = nearest[r * k + a];
        if (!vertical_[q.index] && !outlier_[q.index]) support.push_back(q);
      }
      if (support.size() < 3 || support.size() == k) continue;  // no wall nearby
      const auto [normal, centroid] = plane(support.data(), support.data() + support.size());
      const Eigen::Vector3d p = points_[j].cast<double>();
      // Off the plane by more than the plane's own scatter (3 robust sigmas), and never more than half
      // a leaf: the leaf may be metres when the detector worked coarse, the noise is centimetres.
      residuals.clear();
      for (const auto& q : support)
        residuals.push_back(std::abs(normal.dot(points_[q.index].cast<double>() - centroid)));
      const double sigma = 1.4826 * median(residuals);
      off_surface_[j] = std::abs(normal.dot(p - centroid)) > std::min(0.5 * leaf_, std::max(3.0 * sigma, 1e-3));
    }
  });
  for (std::uint32_t j : judge) off_surface_[j] = off_surface_[j] || vertical_[j];
}

std::vector<std::uint32_t> DateSurface::ascending(const std::vector<std::uint8_t>& marks) {
  std::vector<std::uint32_t> out;
  for (std::size_t j = 0; j < marks.size(); ++j)
    if (marks[j]) out.push_back(static_cast<std::uint32_t>(j));
  return out;
}

std::vector<double> DateSurface::flag(const std::vector<std::uint32_t>& points, const std::vector<Neighbour>& nearest,
                         std::size_t k) {
  std::vector<double> mean_distance(points.size(), 0.0);
  const double min_nz = std::sin(options_.vertical_surface_angle_deg * kPi / 180.0);
  // Each point's own entries only: the same whatever the threads.
  constexpr std::size_t kChunk = 4096;
  parallelFor(points.size(), kChunk, options_.threads, [&](std::size_t first, std::size_t last) {
    for (std::size_t r = first; r < last; ++r) {
      double sum = 0.0;
      const Neighbour* own = &nearest[r * k];  // the point's k nearest, itself first
      for (std::size_t a = 0; a < k; ++a) sum += std::sqrt(static_cast<double>(own[a].d2));
      mean_distance[r] = k > 1 ? sum / static_cast<double>(k - 1) : std::numeric_limits<double>::infinity();
      if (k >= 3) vertical_[points[r]] = std::abs(plane(own, own + k).first.z()) < min_nz;
      flagged_[points[r]] = 1;
    }
  });
  return mean_distance;
}

DateSurface::Height DateSurface::surfaceWithin(int ix, int iy, double lo, double hi, int m) const {
  Height h;
  const auto* own = bucket(ix, iy);
  if (!own) return h;
  auto usable = [&](std::uint32_t j) { return !outlier_[j] && z(j) <= hi; };
  const std::size_t surface = static_cast<std::size_t>(
      std::count_if(own->begin(), own->end(), [&](std::uint32_t j) { return usable(j) && !off_surface_[j]; }));
  if (surface == 0) return h;
  h.found = Found::Surface;
  // The cell's height is the mean of the surface over its area, each point standing for the area
  // nearest to it (samples on a lattice finer than the leaf, each taking its nearest surface point,
  // points of the neighbouring cells included). A plain mean of the points would give the points where
  // walls meet the ground and the roof the weight of extra samples and pull every edge cell to half
  // height; nearest-point areas give them only the thin strip along the wall they stand on.
  // A sample takes no point across a wall of the extent, though: where this date has a hole on the
  // sample's side (the ground at a facade's foot, a slab by a wall), the nearest point across is the
  // roof over the ground or the ground beside the slab, a full storey off. The next nearest on the
  // sample's side stands in; with none near, the sample is unseen (NaN).
  const double s = lattice_.s;
  const double x0 = lattice_.x0 + ix * s, y0 = lattice_.y0 + iy * s;
  // Squares of half the points' spacing: a wall's points, seen from above, leave no gap in its line.
  const double spacing = s / std::sqrt(static_cast<double>(surface));
  WallCrossing walls = wallsAround(ix, iy, 1, lo, hi, std::max(0.5 * spacing, s / m));
  const Bucket* around[9] = {};  // the cell and its ring, row by row
  std::size_t candidates = 0;
  for (int a = 0; a < 9; ++a)
    if ((around[a] = bucket(ix + a % 3 - 1, iy + a / 3 - 1))) candidates += around[a]->size();
  std::vector<Eigen::Vector3d> near;
  near.reserve(candidates);
  for (const auto* b : around)
    if (b)
      for (std::uint32_t j : *b)
        if (usable(j) && !off_surface_[j]) near.push_back(points_[j].cast<double>());
  // Where this date holds two surfaces over one place (a canopy over ground it also saw), the top one
  // is its surface: the points under it are set apart, each sample's nearest among them kept as the
  // lower alternative (Height::z_lower); covered_points.h says which points are under another surface.
  // Judged: the points within two spacings of the cell, where a sample's nearest lies unless in a hole.
  const Eigen::Vector4d judge(x0 - 2.0 * spacing, y0 - 2.0 * spacing, x0 + s + 2.0 * spacing, y0 + s + 2.0 * spacing);
  const std::vector<std::uint8_t> covered = coveredPoints(near, spacing, leaf_, judge, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    return walls.crosses(walls.start(p.x(), p.y()), q.x(), q.y());
  });
  const double reach2 = 9.0 * spacing * spacing;

  std::vector<Eigen::Vector3d> under;
  if (std::find(covered.begin(), covered.end(), 1) != covered.end()) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < near.size(); ++i)
      if (covered[i]) under.push_back(near[i]);
      else near[kept++] = near[i];
    near.resize(kept);
  }
  const NearestInPlane nearest(near, x0 - s, y0 - s, 3.0 * s);
  // A random sampling leaves a gap of two spacings about a sample once in 10^5 samples (Poisson).
  const double unseen2 = spacing_ > 0.0 ? 4.0 * spacing_ * spacing_ : std::numeric_limits<double>::infinity();
  h.z.resize(static_cast<std::size_t>(m) * m);
  for (int b = 0; b < m; ++b)
    for (int a = 0; a < m; ++a) {
      const double x = x0 + (a + 0.5) * s / m, y = y0 + (b + 0.5) * s / m;
      // A sample on a wall's line belongs to either side, and so do the points on the line with it (the
      // wall's foot and top rows, where they pass the junction test): whichever of those the sample took
      // would put the edge at a side of the line's square, wherever the lattice happens to place that
      // square. The nearest point off the line puts the edge halfway between the last points seen on
      // either side, whatever the lattice's phase.
      std::optional<std::size_t> q;
      if (walls.onWall(x, y))
        q = nearest.nearestAccepted(x, y, 4.0 * s * s, [&](std::size_t i) { return !walls.onWall(near[i].x(), near[i].y()); });
      if (!q) q = nearest.nearest(x, y);
      const WallCrossing::Start from = walls.start(x, y);
      // Only points within two cells stand in: a sample farther from this date's surface on its side
      // of the wall lies in a hole of it (and the search stays bounded where a wall has much on its
      // far side).
      if (walls.crosses(from, near[*q].x(), near[*q].y())) {
        q = nearest.nearestAccepted(x, y, 4.0 * s * s, [&](std::size_t i) {
          return !walls.crosses(from, near[i].x(), near[i].y());
        });
        // A sample with no point on its side in reach lies in a hole, and so most likely do the samples
        // around it: each tries every point within two cells, nearly all across the wall.
        if (!q && !walls.prepared()) walls.prepare();
      }
      const std::size_t k = static_cast<std::size_t>(b) * m + a;
      h.z[k] = q ? std::max(near[*q].z(), lo) : std::numeric_limits<double>::quiet_NaN();
      if (!q) continue;
      const double d2 = (near[*q].head<2>() - Eigen::Vector2d(x, y)).squaredNorm();
      if (!(d2 > unseen2)) continue;
      if (h.rim_lo.empty())
        h.rim_lo.assign(h.z.size(), std::numeric_limits<double>::quiet_NaN()), h.rim_hi = h.rim_lo;
      const double rim = std::sqrt(d2) + 2.0 * spacing_;
      double z_lo = h.z[k], z_hi = h.z[k];
      for (const Eigen::Vector3d& p : near)
        if ((p.head<2>() - Eigen::Vector2d(x, y)).squaredNorm() <= rim * rim)
          z_lo = std::min(z_lo, std::max(p.z(), lo)), z_hi = std::max(z_hi, std::max(p.z(), lo));
      h.rim_lo[k] = z_lo, h.rim_hi[k] = z_hi;
    }
  if (!under.empty()) {
    const NearestInPlane below(under, x0 - s, y0 - s, 3.0 * s);
    h.z_lower = h.z;
    for (int b = 0; b < m; ++b)
      for (int a = 0; a < m; ++a) {
        double& z_lower = h.z_lower[static_cast<std::size_t>(b) * m + a];
        if (std::isnan(z_lower)) continue;
        const double x = x0 + (a + 0.5) * s / m, y = y0 + (b + 0.5) * s / m;
        if (const auto q = below.nearestAccepted(x, y, reach2, [](std::size_t) { return true; }))
          z_lower = std::min(z_lower, std::max(under[*q].z(), lo));
      }
  }
  h.top_points = surface;
  return h;
}

}  // namespace volchange::detail
