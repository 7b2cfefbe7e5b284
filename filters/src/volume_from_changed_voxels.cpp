#include <volchange/filters/volume_from_changed_voxels.h>

#include <volchange/common/error.h>

#include "cell_table.h"
#include "date_surface.h"
#include "enclosed_cells.h"
#include "ground_lattice.h"
#include "median.h"
#include "wall_crossing.h"
#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iterator>
#include <future>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

namespace volchange {

namespace {

/// Vertical interval [lo, hi] of a column.
struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void extend(double a, double b) {
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  bool empty() const { return lo > hi; }
};

/// The heights at which one date holds points, in leaves, per ground cell around the change: for the
/// test of whether a sample lies in a hole of that date's surface (holeRimLevels).
class DateLevels {
 public:
  /// Indexes the points of \p cloud over \p cells (ix, iy).
  DateLevels(const PointCloud& cloud, const detail::GroundLattice& lattice, const std::vector<std::pair<int, int>>& cells,
             double leaf, int threads)
      : lattice_(lattice), leaf_(leaf), index_(2 * cells.size()), levels_(cells.size()) {
    for (std::size_t c = 0; c < cells.size(); ++c) index_.emplace(cells[c].first, cells[c].second, static_cast<std::uint32_t>(c));
    index_.indexRectangle();
    const auto& points = cloud.points;
    std::vector<std::pair<std::uint32_t, int>> found;  // (cell, level)
    std::vector<std::vector<std::pair<std::uint32_t, int>>> chunks(32);
    const std::size_t chunk = std::max<std::size_t>(1 << 16, (points.size() + chunks.size() - 1) / chunks.size());
    parallelFor(points.size(), chunk, threads, [&](std::size_t first, std::size_t last) {
      auto& mine = chunks[first / chunk];
      for (std::size_t i = first; i < last; ++i) {
        const Eigen::Vector3f& p = points[i];
        if (const std::uint32_t* c = index_.findScreened(lattice.ix(p.x()), lattice.iy(p.y())))
          mine.emplace_back(*c, levelOf(p.z()));
      }
    });
    for (const auto& mine : chunks)
      for (const auto& [c, level] : mine) levels_[c].push_back(level);
    for (auto& l : levels_) {
      std::sort(l.begin(), l.end());
      l.erase(std::unique(l.begin(), l.end()), l.end());
    }
  }
  int levelOf(double z) const { return static_cast<int>(std::floor(z / leaf_)); }
  double heightOf(int level) const { return (level + 0.5) * leaf_; }

  /// The levels at which this date holds points all around cell (ix, iy): in each of the 8 directions
  /// (along the rows, the columns and the diagonals), within \p rings cells, a point within a level of
  /// it. Ascending. A surface of the date there with no point over the cell itself is a hole in it (an
  /// occlusion in a roof the date saw all around), where the date's surface under the hole (the
  /// building's underside, seen from below) is not its surface over the place.
  std::vector<int> holeRimLevels(int ix, int iy, int rings) const {
    static constexpr int kDirections[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}};
    std::vector<int> rim;
    for (int d = 0; d < 8; ++d) {
      std::vector<int> along;  // the levels held along direction d, each widened by one either side
      for (int k = 1; k <= rings; ++k)
        if (const std::uint32_t* c = index_.find(ix + k * kDirections[d][0], iy + k * kDirections[d][1]))
          for (const int l : levels_[*c]) along.insert(along.end(), {l - 1, l, l + 1});
      std::sort(along.begin(), along.end());
      along.erase(std::unique(along.begin(), along.end()), along.end());
      if (d == 0) rim = std::move(along);
      else {
        std::vector<int> both;
        std::set_intersection(rim.begin(), rim.end(), along.begin(), along.end(), std::back_inserter(both));
        rim = std::move(both);
      }
      if (rim.empty()) break;
    }
    return rim;
  }

 private:
  detail::GroundLattice lattice_;
  double leaf_;
  detail::CellTable<std::uint32_t> index_;
  std::vector<std::vector<int>> levels_;
};

/// The change extent of every cell a changed voxel overlaps (an open overlap: touching edges don't count).
std::map<std::pair<int, int>, Extent> changeExtents(const ChangedVoxels& voxels, const detail::GroundLattice& lattice) {
  std::map<std::pair<int, int>, Extent> extents;  // ordered: deterministic iteration by (ix, iy)
  const double eps = 1e-6 * lattice.s;
  for (const auto& v : voxels) {
    const double h = 0.5 * v.size;
    const int ix0 = lattice.ix(v.center.x() - h + eps), ix1 = lattice.ix(v.center.x() + h - eps);
    const int iy0 = lattice.iy(v.center.y() - h + eps), iy1 = lattice.iy(v.center.y() + h - eps);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) extents[{iy, ix}].extend(v.center.z() - h, v.center.z() + h);
  }
  return extents;
}

/// Each cell's extent widened to those of the changed cells within \p rings cells. Where one date has a
/// hole, the detector sees no change of that date there and the cell's extent stops short of that date's
/// surface (a hole in the new roof of a removed storey leaves only the old roof's voxels): the
/// neighbours' extents restore it, so that the surface found around the hole is not clipped away.
std::map<std::pair<int, int>, Extent> dilatedExtents(const std::map<std::pair<int, int>, Extent>& extents, int rings) {
  // The square's union as a pass along the rows, then one along the columns: 2 (2r + 1) steps per cell,
  // not (2r + 1)^2 (rings are many where the cells are small).
  detail::CellTable<Extent> along_rows(2 * extents.size());
  for (const auto& [ij, e] : extents)
    for (int dx = -rings; dx <= rings; ++dx) along_rows.emplace(ij.second + dx, ij.first, Extent{}).first->extend(e.lo, e.hi);
  std::map<std::pair<int, int>, Extent> out;
  for (const auto& [ij, e] : extents) {
    Extent d;
    for (int dy = -rings; dy <= rings; ++dy)
      if (const Extent* row = along_rows.find(ij.second, ij.first + dy)) d.extend(row->lo, row->hi);
    out.emplace_hint(out.end(), ij, d);
  }
  return out;
}

/// The top up to which each cell's points are gathered: the highest top of the extents within \p reach
/// cells (any cell, changed or not), by rows then columns as above.
detail::CellTable<double> gatherTops(const std::map<std::pair<int, int>, Extent>& extents, int reach, double above) {
  const double lowest = -std::numeric_limits<double>::infinity();
  detail::CellTable<double> along_rows(2 * extents.size());
  std::vector<std::pair<int, int>> row_cells;  // (ix, iy), in the order first reached
  for (const auto& [ij, e] : extents)
    for (int dx = -reach; dx <= reach; ++dx) {
      const auto [top, fresh] = along_rows.emplace(ij.second + dx, ij.first, lowest);
      if (fresh) row_cells.emplace_back(ij.second + dx, ij.first);
      *top = std::max(*top, e.hi + above);
    }
  detail::CellTable<double> tops(2 * row_cells.size());
  for (const auto& [ix, iy] : row_cells) {
    const double row_top = *along_rows.find(ix, iy);
    for (int dy = -reach; dy <= reach; ++dy) {
      double* top = tops.emplace(ix, iy + dy, lowest).first;
      *top = std::max(*top, row_top);
    }
  }
  tops.indexRectangle();  // asked for every point of both clouds
  return tops;
}

/// Runs \p each(0) (the reference's work) and \p each(1) (the target's), which share nothing: side by side
/// (their serial parts would otherwise leave a core idle), unless one thread is asked for.
template <typename Each>
void forBothDates(int threads, const Each& each) {
  std::future<void> target;
  if (threads != 1) target = std::async(std::launch::async, [&] { each(1); });
  each(0);
  if (target.valid()) target.get();
  else each(1);
}

/// A part of a cell: its share of the cell's area and its mean height change.
struct Block {
  double weight = 1.0, height_change = 0.0;
};

/// The blocks a cell's volumes are summed over: squares of the cell's samples, each holding about
/// \p min_points of the sparser date's \p points (at most 8 x 8 blocks). A cell is a multiple of the
/// voxels' leaf, and at a coarse leaf it holds far more points than its height needs: one height per
/// cell nets a removal against an addition beside it (a car gone from one bay, another parked in the
/// next, both in a cell) and the removed and added volumes both lose their common part. Blocks of a
/// few points keep them apart; fewer points per block would let the noise's positive parts add up
/// (every block's volume is the positive part of its mean change). Samples either date left unseen
/// (NaN in both) count in no block.
std::vector<Block> subCellBlocks(const std::vector<double>& reference, const std::vector<double>& target, int m,
                                 std::size_t points, int min_points) {
  const int q = std::clamp(static_cast<int>(std::floor(std::sqrt(static_cast<double>(points) / min_points))), 1,
                           std::min(8, m));
  std::vector<double> sum(static_cast<std::size_t>(q) * q, 0.0);
  std::vector<int> count(sum.size(), 0);
  for (int b = 0; b < m; ++b)
    for (int a = 0; a < m; ++a) {
      const std::size_t k = static_cast<std::size_t>(b) * m + a;
      if (std::isnan(reference[k]) || std::isnan(target[k])) continue;
      const std::size_t block = static_cast<std::size_t>(b * q / m) * q + a * q / m;
      sum[block] += target[k] - reference[k];
      ++count[block];
    }
  int seen = 0;
  for (const int n : count) seen += n;
  std::vector<Block> blocks;
  for (std::size_t i = 0; i < sum.size(); ++i)
    if (count[i] > 0) blocks.push_back({static_cast<double>(count[i]) / seen, sum[i] / count[i]});
  return blocks;
}

/// How much more (\p more) or less (\p less) removed and added height (over the cell, m) the samples one
/// date did not see could hold: such a sample's height is its nearest point's, the far side of a hole,
/// but could be any on the hole's rim (DateSurface::Height::rim_lo, rim_hi). Not noise: a hole's rim
/// is the ground one side and a roof the other, and the data cannot say where the edge ran inside it.
void unseenRanges(const detail::DateSurface::Height& reference, const detail::DateSurface::Height& target, double more[2],
                  double less[2]) {
  if (reference.rim_lo.empty() && target.rim_lo.empty()) return;
  const auto range = [](const detail::DateSurface::Height& h, std::size_t k) {
    if (h.rim_lo.empty() || std::isnan(h.rim_lo[k])) return std::pair<double, double>{h.z[k], h.z[k]};
    return std::pair<double, double>{h.rim_lo[k], h.rim_hi[k]};
  };
  const double per_sample = 1.0 / static_cast<double>(reference.z.size());
  for (std::size_t k = 0; k < reference.z.size(); ++k) {
    const double r = reference.z[k], t = target.z[k];
    if (std::isnan(r) || std::isnan(t)) continue;
    const auto [r_lo, r_hi] = range(reference, k);
    const auto [t_lo, t_hi] = range(target, k);
    if (r_lo == r_hi && t_lo == t_hi) continue;
    const double removed = std::max(0.0, r - t), added = std::max(0.0, t - r);
    more[0] += per_sample * (std::max(0.0, r_hi - t_lo) - removed);
    less[0] += per_sample * (removed - std::max(0.0, r_lo - t_hi));
    more[1] += per_sample * (std::max(0.0, t_hi - r_lo) - added);
    less[1] += per_sample * (added - std::max(0.0, t_lo - r_hi));
  }
}

/// What a cell's two heights' independent errors are measured from (see Measured::spread).
struct HeightErrors {
  double spread[2];
  std::size_t points[2];
  bool filled[2];
  double lower_by[2];  // how much lower the date's second surface under its top would put it (<= 0)
  std::vector<Block> blocks;  // the cell's parts (subCellBlocks), never empty
  double unseen_more[2], unseen_less[2];  // unseenRanges
};

/// A cell of side s and n points that a step of height h crosses halfway spreads by h / 2 beyond the
/// noise; its edge lies anywhere over a point's spacing s / sqrt(n) (uniform: s / sqrt(12 n)), a volume
/// error of h s^2 / sqrt(12 n) = (spread / n)^(1/2) s^2 / sqrt(3).
constexpr double kEdgePlacement = 0.57735026918962576;

/// Each cell's height_change_sigma and the volumes' intervals from the cells' \p errors (parallel to
/// summary.cells) and summary.registration_sigma_m: the model in the header.
void setIntervals(std::vector<HeightErrors>& errors, double point_noise, VolumeFromChangedVoxels::Summary& summary) {
  // Each date's noise, a floor under every cell's spread (a cell of one or two points shows none): the
  // detector's measure when given, else the median spread over the cells it measured from 3 points or more.
  double noise2[2] = {point_noise * point_noise, point_noise * point_noise};
  for (int d = 0; d < 2 && !(point_noise > 0.0); ++d) {
    std::vector<double> spreads;
    for (const HeightErrors& e : errors)
      if (!e.filled[d] && e.points[d] >= 3) spreads.push_back(e.spread[d]);
    if (!spreads.empty()) noise2[d] = detail::median(std::move(spreads));
  }
  summary.reference_noise_m = std::sqrt(noise2[0]);
  summary.target_noise_m = std::sqrt(noise2[1]);
  const double area = summary.grid_size * summary.grid_size;
  const double z95 = VolumeInterval::kZ95;
  // A cell that did not change shows |dh| > LoD by chance at 5%; its expected volume there, per side, is
  // sigma_dh phi(1.96) (the normal's partial mean beyond 1.96): what cells of no change put into the
  // thresholded volume. Every cell may be one.
  const double chance_beyond = std::exp(-0.5 * z95 * z95) / std::sqrt(2.0 * 3.14159265358979323846);
  double random2[2] = {0.0, 0.0}, above[2] = {0.0, 0.0}, area_counted[2] = {0.0, 0.0}, by_chance = 0.0;
  double below[2] = {0.0, 0.0}, beyond[2] = {0.0, 0.0};  // the two-surface columns' other choices
  double edges[2] = {0.0, 0.0};  // the footprint edges' placement, summed whole
  double unseen_more[2] = {0.0, 0.0}, unseen_less[2] = {0.0, 0.0};  // the holes' rims, summed whole
  summary.cells_two_surface = 0;
  std::vector<double> lods;
  lods.reserve(errors.size());
  std::vector<std::array<std::uint8_t, 2>> detected(errors.size(), {0, 0});  // a block beyond its LoD: removed, added
  summary.cells_below_detection = 0;
  for (std::size_t c = 0; c < errors.size(); ++c) {
    HeightErrors& e = errors[c];
    // A measured height's error is the noise over its points, independent from cell to cell, and, where
    // the surface spreads beyond the noise (a footprint edge crosses the cell), where the edge lies:
    // anywhere between the last points either side, by rules that place every edge of a footprint
    // alike, so that part is summed whole over the cells (a footprint shrunk by a fraction of a spacing
    // is shrunk all round). A filled hole's error is its ring's spread, independent.
    double variance = 0.0, independent = 0.0, edge = 0.0;
    for (int d = 0; d < 2; ++d) {
      const double n = static_cast<double>(std::max<std::size_t>(e.points[d], 1));
      if (e.filled[d]) {
        independent += e.spread[d] + noise2[d];
        variance += e.spread[d] + noise2[d];
      } else {
        independent += noise2[d] / n;
        edge += kEdgePlacement * std::sqrt(std::max(0.0, e.spread[d] - noise2[d]) / n);
        variance += std::max(e.spread[d], noise2[d]) / n;
      }
    }
    VolumeFromChangedVoxels::Cell& cell = summary.cells[c];
    cell.height_change_sigma = std::sqrt(variance);
    const double lod = z95 * cell.height_change_sigma;
    lods.push_back(lod);
    const double dh = cell.height_change;
    summary.cells_below_detection += std::abs(dh) < lod ? 1 : 0;
    // The cell's volumes are its blocks' where a block lost and another gained far beyond their noise
    // (a block of a share w of the cell's points: sigma over sqrt(w); 4 sigmas, so that of the many
    // cells of a large change few split by chance); elsewhere the cell's net change, whose noise is the
    // cell's, not the larger positive parts of its blocks' noise.
    constexpr double kMixedSigmas = 4.0;
    const auto beyondNoise = [&](const Block& b, double sign) {
      return sign * b.height_change > kMixedSigmas * std::sqrt(independent / b.weight);
    };
    const bool mixed = std::any_of(e.blocks.begin(), e.blocks.end(), [&](const Block& b) { return beyondNoise(b, -1.0); }) &&
                       std::any_of(e.blocks.begin(), e.blocks.end(), [&](const Block& b) { return beyondNoise(b, 1.0); });
    if (!mixed) e.blocks = {Block{1.0, dh}};
    for (const Block& b : e.blocks) {
      cell.removed_height += b.weight * std::max(0.0, -b.height_change);
      cell.added_height += b.weight * std::max(0.0, b.height_change);
    }
    for (const Block& b : e.blocks)
      if (std::abs(b.height_change) > lod / std::sqrt(b.weight)) detected[c][b.height_change < 0.0 ? 0 : 1] = 1;
    // A block of a share w of the cell's points has its change's sigma over sqrt(w).
    for (const Block& b : e.blocks) by_chance += area * std::sqrt(b.weight) * cell.height_change_sigma * chance_beyond;
    // A column where a date holds two surfaces (a canopy over ground it saw) is measured from its top;
    // the volume from either date's lower surface is as likely (the space between was seen empty, and
    // what counts as solid there is the user's call): the interval spans every choice.
    if (e.lower_by[0] < 0.0 || e.lower_by[1] < 0.0) {
      ++summary.cells_two_surface;
      double least[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}, most[2] = {0.0, 0.0};
      for (const double r : {0.0, e.lower_by[0]})
        for (const double t : {0.0, e.lower_by[1]}) {
          const double alternative = dh + t - r;
          const double part[2] = {std::max(0.0, -alternative), std::max(0.0, alternative)};
          for (int k = 0; k < 2; ++k) least[k] = std::min(least[k], part[k]), most[k] = std::max(most[k], part[k]);
        }
      const double part[2] = {std::max(0.0, -dh), std::max(0.0, dh)};
      for (int k = 0; k < 2; ++k) below[k] += area * (part[k] - least[k]), beyond[k] += area * (most[k] - part[k]);
    }
    // Each volume takes the share of the cell its blocks of that sign cover: a mean over a share w of
    // the points has w times the area and 1 / w times the variance.
    double share[2] = {0.0, 0.0};
    for (const Block& b : e.blocks) {
      if (b.height_change == 0.0) continue;  // in neither volume
      const int k = b.height_change < 0.0 ? 0 : 1;  // removed, added
      share[k] += b.weight;
      if (std::abs(b.height_change) > lod / std::sqrt(b.weight)) above[k] += area * b.weight * std::abs(b.height_change);
    }
    for (int k = 0; k < 2; ++k) {
      unseen_more[k] += area * e.unseen_more[k], unseen_less[k] += area * e.unseen_less[k];
      random2[k] += area * area * share[k] * independent;
      edges[k] += area * share[k] * edge;
      area_counted[k] += area * share[k];
    }
  }
  summary.median_level_of_detection_m = lods.empty() ? 0.0 : detail::median(std::move(lods));
  // The estimates count a cell's change where it is detected: beyond the cell's level of detection, or
  // joined to such a cell (8-connected) by cells that changed the same way (a change's edges, where it
  // covers part of a cell, lie within the noise of the cells they cross). A change within the noise of
  // cells none of which shows one beyond it may be none at all (the positive parts of the noise over a
  // no-change control's flagged cells: 1.5-2 m3 per 1,000 m2): the intervals reach up to it
  // (VolumeInterval::undetected_m3), the estimates leave it out.
  double undetected[2] = {0.0, 0.0};
  {
    detail::CellTable<std::uint32_t> index(2 * summary.cells.size());
    for (std::size_t c = 0; c < summary.cells.size(); ++c)
      index.emplace(summary.cells[c].ix, summary.cells[c].iy, static_cast<std::uint32_t>(c));
    for (int k = 0; k < 2; ++k) {
      const auto part = [&](const VolumeFromChangedVoxels::Cell& cell) { return k == 0 ? cell.removed_height : cell.added_height; };
      std::vector<std::uint8_t> counted(summary.cells.size(), 0);
      std::vector<std::uint32_t> front;
      for (std::size_t c = 0; c < summary.cells.size(); ++c)
        if (detected[c][k]) counted[c] = 1, front.push_back(static_cast<std::uint32_t>(c));
      while (!front.empty()) {
        const VolumeFromChangedVoxels::Cell& cell = summary.cells[front.back()];
        front.pop_back();
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (const std::uint32_t* n = index.find(cell.ix + dx, cell.iy + dy))
              if (!counted[*n] && part(summary.cells[*n]) > 0.0) counted[*n] = 1, front.push_back(*n);
      }
      for (std::size_t c = 0; c < summary.cells.size(); ++c) {
        (k == 0 ? summary.removed_m3 : summary.added_m3) += counted[c] ? area * part(summary.cells[c]) : 0.0;
        undetected[k] += counted[c] ? 0.0 : area * part(summary.cells[c]);
      }
    }
  }
  VolumeInterval* intervals[2] = {&summary.removed_interval, &summary.added_interval};
  const double volumes[2] = {summary.removed_m3, summary.added_m3};
  for (int k = 0; k < 2; ++k) {
    intervals[k]->volume_m3 = volumes[k];
    intervals[k]->above_detection_m3 = above[k] - by_chance;
    intervals[k]->random_sigma_m3 = std::sqrt(random2[k]);
    intervals[k]->systematic_sigma_m3 = area_counted[k] * summary.registration_sigma_m;
    intervals[k]->edge_sigma_m3 = edges[k];
    intervals[k]->two_surface_below_m3 = below[k];
    intervals[k]->two_surface_above_m3 = beyond[k];
    intervals[k]->unseen_below_m3 = unseen_less[k];
    intervals[k]->unseen_above_m3 = unseen_more[k];
    intervals[k]->undetected_m3 = undetected[k];
  }
  // Said when it matters: when a choice of surface moves a volume by more than its noise does.
  const auto material = [&](int k) {
    return below[k] + beyond[k] > VolumeInterval::kZ95 * intervals[k]->sigma_m3();
  };
  if (summary.cells_two_surface > 0 && (material(0) || material(1))) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "%d volume cells (%.1f m2) hold two surfaces of one date (a canopy or an overhang over ground that "
                  "date also saw): measured from the top surface; from the lower one the volumes could be "
                  "removed %.1f to %.1f m3, added %.1f to %.1f m3 (in the 95%% intervals)",
                  summary.cells_two_surface, summary.cells_two_surface * area, volumes[0] - below[0],
                  volumes[0] + beyond[0], volumes[1] - below[1], volumes[1] + beyond[1]);
    summary.warnings.push_back(text);
  }
}

/// The rings of cells of size \p s that reach \p distance: the nearest whole number, at least one.
int ringsFor(double distance, double s) {
  if (!(distance > 0.0)) return 0;
  return static_cast<int>(std::clamp(std::round(distance / s), 1.0, 1e4));
}

/// The smallest multiple of the leaf size whose cells hold min_points points of each date inside the
/// change extent (median over the cells under the change). Walls and outliers are counted too: this
/// only sizes the grid, it does not measure heights.
double chooseGridSize(const ChangedVoxels& voxels, double leaf, const Eigen::Vector2d& lattice_origin,
                      const PointCloud& reference, const PointCloud& target, int min_points, int threads) {
  constexpr int kMaxMultiple = 64;
  const PointCloud* clouds[2] = {&reference, &target};
  // Each chunk of points counts into its own tally, summed after: the lookups run in parallel and the
  // counts are the same whatever the threads. At most kMaxTallies chunks, so the tallies stay small.
  constexpr std::size_t kMaxTallies = 32;
  const std::size_t chunk = std::max<std::size_t>(
      1 << 16, (std::max(reference.size(), target.size()) + kMaxTallies - 1) / kMaxTallies);
  std::vector<std::vector<int>> tallies(kMaxTallies);
  for (int k = 1; k <= kMaxMultiple; ++k) {
    const detail::GroundLattice lattice{lattice_origin.x(), lattice_origin.y(), k * leaf};
    const auto extents = changeExtents(voxels, lattice);
    std::vector<Extent> extent;
    extent.reserve(extents.size());
    detail::CellTable<std::uint32_t> cell_of(extents.size());
    for (const auto& [ij, e] : extents) {
      cell_of.emplace(ij.second, ij.first, static_cast<std::uint32_t>(extent.size()));
      extent.push_back(e);
    }
    cell_of.indexRectangle();
    std::vector<int> counts[2];
    for (int d = 0; d < 2; ++d) {
      const auto& points = clouds[d]->points;
      const std::size_t chunks = (points.size() + chunk - 1) / chunk;
      parallelFor(points.size(), chunk, threads, [&](std::size_t first, std::size_t last) {
        std::vector<int>& tally = tallies[first / chunk];
        tally.assign(extent.size(), 0);
        for (std::size_t i = first; i < last; ++i) {
          const Eigen::Vector3f& p = points[i];
          const std::uint32_t* c = cell_of.findScreened(lattice.ix(p.x()), lattice.iy(p.y()));
          if (c && p.z() >= extent[*c].lo - leaf && p.z() <= extent[*c].hi + leaf) ++tally[*c];
        }
      });
      counts[d].assign(extent.size(), 0);
      for (std::size_t t = 0; t < chunks; ++t)
        for (std::size_t c = 0; c < extent.size(); ++c) counts[d][c] += tallies[t][c];
    }
    std::vector<double> fewest(extent.size());
    for (std::size_t c = 0; c < extent.size(); ++c) fewest[c] = std::min(counts[0][c], counts[1][c]);
    if (detail::median(fewest) >= min_points || k == kMaxMultiple) return lattice.s;
  }
  return leaf * kMaxMultiple;
}

}  // namespace

VolumeFromChangedVoxels::Summary VolumeFromChangedVoxels::compute() {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options_.IsValid(&why)) throw Error("VolumeFromChangedVoxels: invalid options: " + why);
  if (!reference_ || !target_) throw Error("VolumeFromChangedVoxels: the reference and target clouds must be set");
  if ((reference_->shift - target_->shift).cwiseAbs().maxCoeff() > 1e-6)
    throw Error("VolumeFromChangedVoxels: the reference and target clouds have different shifts; read the target "
                "with the reference's shift");
  Summary summary;
  summary.changed_voxels = voxels_.size();
  summary.grid_size = options_.grid_size;
  summary.registration_sigma_m =
      std::max(options_.registration_residual / std::sqrt(3.0), measured_.registration_sigma_m);
  if (voxels_.empty()) {
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
  }
  double leaf = std::numeric_limits<double>::infinity();
  for (const auto& v : voxels_) {
    if (!(v.size > 0.0) || !v.center.allFinite())
      throw Error("VolumeFromChangedVoxels: a changed voxel has a non-positive size or a non-finite centre");
    leaf = std::min(leaf, v.size);
  }
  // The lattice passes through the lowest corner of the finest voxels (whatever their order), so cells
  // that are multiples of the leaf size follow the voxel lattice and a voxel never straddles two cells.
  Eigen::Vector2d lattice_origin = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  for (const auto& v : voxels_)
    if (v.size == leaf) lattice_origin = lattice_origin.cwiseMin(v.center.head<2>() - Eigen::Vector2d::Constant(0.5 * leaf));
  reportProgress(options_.progress, "volume: grid", 0.0);
  if (summary.grid_size <= 0.0) {
    summary.grid_size =
        chooseGridSize(voxels_, leaf, lattice_origin, *reference_, *target_, options_.min_points_per_cell,
                       options_.threads);
    summary.grid_size_automatic = true;
  }
  const detail::GroundLattice lattice{lattice_origin.x(), lattice_origin.y(), summary.grid_size};
  const int rings = ringsFor(options_.hole_fill_distance, lattice.s);
  summary.hole_fill_rings = rings;
  // The footprint's holes, up to the width the rings fill from both sides, are measured with it: where one
  // date saw nothing of a surface that went, the other's changed surroundings give the change's extent.
  std::map<std::pair<int, int>, Extent> footprint = changeExtents(voxels_, lattice);
  std::vector<std::pair<int, int>> footprint_cells;
  footprint_cells.reserve(footprint.size());
  for (const auto& cell : footprint) footprint_cells.push_back(cell.first);
  for (const auto& ij : detail::enclosedCells(footprint_cells, 2 * rings)) footprint.emplace(ij, Extent{});
  const auto extents = dilatedExtents(footprint, rings);
  // Each date's levels over the extents' cells and the rings around them, for the hole test.
  std::vector<std::pair<int, int>> level_cells;  // (ix, iy)
  {
    detail::CellTable<char> seen(extents.size());
    for (const auto& cell : extents)
      for (int dy = -rings; dy <= rings; ++dy)
        for (int dx = -rings; dx <= rings; ++dx)
          if ((dx == 0 || dy == 0 || std::abs(dx) == std::abs(dy)) &&
              seen.emplace(cell.first.second + dx, cell.first.first + dy, 0).second)
            level_cells.emplace_back(cell.first.second + dx, cell.first.first + dy);
  }
  const DateLevels levels[2] = {DateLevels(*reference_, lattice, level_cells, leaf, options_.threads),
                                DateLevels(*target_, lattice, level_cells, leaf, options_.threads)};

  // Every cell a hole may take its height from is gathered, up to the top of the change extents it serves
  // and 3 leaves above it: neighbours for the normals of its top points. In two steps: around every cell
  // out to the first rings, and around the holes those leave open out to all of them. Most holes fill
  // from the first ring, and all the rings around every changed cell of a dense survey are most of it
  // (a 20M-point pair: 85% of the points gathered, against 30%).
  constexpr int kFirstRings = 3;
  const int first_rings = std::min(rings, kFirstRings);
  const double normals_margin = 3.0 * leaf;
  const detail::CellTable<double> gather_top = gatherTops(extents, first_rings + 1, normals_margin);
  // The heights read the classes of the points in the measured cells and their ring only.
  std::vector<std::pair<int, int>> measured_cells;
  for (const auto& [ij, e] : extents)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) measured_cells.emplace_back(ij.second + dx, ij.first + dy);
  std::sort(measured_cells.begin(), measured_cells.end());
  measured_cells.erase(std::unique(measured_cells.begin(), measured_cells.end()), measured_cells.end());
  std::vector<std::pair<int, int>> extent_cells;  // (ix, iy)
  extent_cells.reserve(extents.size());
  for (const auto& cell : extents) extent_cells.emplace_back(cell.first.second, cell.first.first);
  reportProgress(options_.progress, "volume: surfaces", 0.1);
  // The two dates' surfaces share nothing: the target's is built beside the reference's (their serial
  // parts, gathering and sorting, would otherwise leave a core idle), unless one thread is asked for.
  const auto surfaceOf = [&](const PointCloud& cloud) {
    detail::DateSurface surface(cloud, lattice, gather_top, options_, leaf);
    surface.classifyCells(measured_cells);
    surface.setSpacingFrom(extent_cells);
    return surface;
  };
  std::future<detail::DateSurface> target_surface;
  if (options_.threads != 1) target_surface = std::async(std::launch::async, surfaceOf, std::cref(*target_));
  detail::DateSurface reference = surfaceOf(*reference_);
  reportProgress(options_.progress, "volume: surfaces", 0.4);
  detail::DateSurface target = target_surface.valid() ? target_surface.get() : surfaceOf(*target_);
  reportProgress(options_.progress, "volume: heights", 0.7);

  // Every cell is measured on its own (in parallel), then gathered in the extents' order. A date with a
  // hole in a cell takes its height from the rings around it, measured once their points are classified.
  struct Measured {
    Cell cell;
    bool left_out = false;
    int samples = 0;
    bool hole[2] = {false, false};  // the date has no height of its own here
    bool filled[2] = {false, false};  // ... and took one from a ring of cells around
    double seen[2] = {0.0, 0.0};  // the fraction of the samples the date sees
    std::size_t used[2] = {0, 0};
    // The height's independent error: the surface's spread over the cell (samples' variance) with the
    // points it comes from, or, for a filled hole, the spread of its ring about the filled height.
    double spread[2] = {0.0, 0.0};
    double lower_by[2] = {0.0, 0.0};  // the date's lower surface under its top (DateSurface::Height::lowerBy)
    std::vector<Block> blocks;  // the cell's parts the volumes sum (subCellBlocks); empty: the cell whole
    double unseen_more[2] = {0.0, 0.0}, unseen_less[2] = {0.0, 0.0};  // unseenRanges, removed and added
    double fill_range[2][2] = {{0.0, 0.0}, {0.0, 0.0}};  // a filled date's lowest and highest ring cell
  };
  const std::vector<std::pair<std::pair<int, int>, Extent>> ordered(extents.begin(), extents.end());
  std::vector<Measured> measured(ordered.size());
  detail::DateSurface* dates[2] = {&reference, &target};
  const auto heightsOf = [](Measured& m) { return std::array<double*, 2>{&m.cell.reference_height, &m.cell.target_height}; };
  constexpr std::size_t kCellsPerChunk = 16;
  parallelFor(ordered.size(), kCellsPerChunk, options_.threads, [&](std::size_t first, std::size_t last) {
    for (std::size_t c = first; c < last; ++c) {
      const auto [iy, ix] = ordered[c].first;
      const Extent& e = ordered[c].second;
      const double lo = e.lo - leaf, hi = e.hi + leaf;
      Measured& m = measured[c];
      m.cell.ix = ix;
      m.cell.iy = iy;
      m.samples = std::max(reference.samplesPerSide(ix, iy, hi), target.samplesPerSide(ix, iy, hi));
      detail::DateSurface::Height heights[2] = {reference.measure(ix, iy, lo, hi, m.samples),
                                        target.measure(ix, iy, lo, hi, m.samples)};
      // Where one date sees its surface at a sample and the other does not (its surface there lies
      // across a wall from a hole), nothing shows a change at that sample: missing data is not change.
      const std::vector<int> rims[2] = {levels[0].holeRimLevels(ix, iy, rings), levels[1].holeRimLevels(ix, iy, rings)};
      if (heights[0].found == detail::DateSurface::Found::Surface && heights[1].found == detail::DateSurface::Found::Surface)
        for (std::size_t k = 0; k < heights[0].z.size(); ++k) {
          double& r = heights[0].z[k];
          double& t = heights[1].z[k];
          if (std::isnan(r)) r = t;
          else if (std::isnan(t)) t = r;
          // A height difference is change only where the lower date saw the place: where that date
          // holds a surface all around the cell at a level above its surface here (holeRimLevels), its
          // surface here is what it saw through a hole in that one (a roof's occlusion hole over the
          // building's underside, seen from below: 9 m a cell on the facade family's no-change control,
          // where the dates' densities differ and both surfaces over the hole are flagged). Its surface
          // is the rim's level (the highest in the extent): at the other date's, nothing changed here;
          // below it, the change reaches down to the rim only; above it (a hole in a storey's new roof),
          // the change is the other way.
          if (std::isnan(r) || std::abs(r - t) <= 3.0 * leaf) continue;
          const int below = r > t ? 1 : 0;
          double& lower = below == 1 ? t : r;
          const double upper = std::max(r, t);
          const std::vector<int>& rim = rims[below];
          // Levels are a leaf thick and widened by one either side: within two leaves of a surface, the same.
          for (auto l = rim.rbegin(); l != rim.rend(); ++l) {
            const double level = levels[below].heightOf(*l);
            if (level > hi + leaf) continue;
            if (level <= lower + 2.0 * leaf) break;
            lower = std::abs(level - upper) <= 2.0 * leaf ? upper : level;
            break;
          }
        }
      if (heights[0].found == detail::DateSurface::Found::Surface && heights[1].found == detail::DateSurface::Found::Surface) {
        unseenRanges(heights[0], heights[1], m.unseen_more, m.unseen_less);
        m.blocks = subCellBlocks(heights[0].z, heights[1].z, m.samples,
                                 std::min(heights[0].top_points, heights[1].top_points), options_.min_points_per_cell);
      }
      const auto height = heightsOf(m);
      for (int d = 0; d < 2; ++d) {
        m.seen[d] = heights[d].seen();
        const double mean =
            heights[d].found == detail::DateSurface::Found::Surface ? heights[d].mean() : std::numeric_limits<double>::quiet_NaN();
        m.hole[d] = std::isnan(mean);
        if (!m.hole[d])
          *height[d] = mean, m.used[d] = heights[d].top_points, m.spread[d] = heights[d].variance(),
          m.lower_by[d] = heights[d].lowerBy();
      }
    }
  });
  // A hole takes its height from the nearest ring of cells that has any, ring by ring: each ring's cells
  // and their own rings are classified only for the holes the rings before left unfilled (most fill
  // from the first ring).
  const double s = lattice.s;
  // Whether most of what a ring cell saw (its samples within two spacings of its points) lies across a
  // wall from (x, y): its surface is the far side's.
  const auto seenAcross = [&](const detail::WallCrossing& walls, double x, double y,
                              const detail::DateSurface::Height& h, int ix, int iy, int samples) {
    if (walls.empty()) return false;
    const detail::WallCrossing::Start from = walls.start(x, y);
    int seen = 0, across = 0;
    for (std::size_t k = 0; k < h.z.size(); ++k)
      if (!std::isnan(h.z[k]) && (h.rim_lo.empty() || std::isnan(h.rim_lo[k]))) {
        ++seen;
        across += walls.crosses(from, lattice.x0 + (ix + (static_cast<double>(k % samples) + 0.5) / samples) * s,
                                lattice.y0 + (iy + (static_cast<double>(k / samples) + 0.5) / samples) * s);
      }
    return 2 * across > seen;
  };
  int classified = 1;  // the cells within this many rings of every hole (the measured cells' ring)
  for (int ring = 1; ring <= rings; ++ring) {
    if (ring == first_rings + 1) {
      const auto gatherFarther = [&](int d) {
        std::map<std::pair<int, int>, Extent> open;
        for (std::size_t c = 0; c < measured.size(); ++c)
          if (measured[c].hole[d] && !measured[c].filled[d]) open.insert(ordered[c]);
        if (!open.empty()) dates[d]->gatherMore(gatherTops(open, rings + 1, normals_margin), gather_top);
      };
      forBothDates(options_.threads, gatherFarther);
    }
    // Ring `ring` reads the classes of the cells within ring + 1 of its holes. A classification scans all
    // the date's gathered points once, however few cells it is asked for, so the squares around the open
    // holes are classified out to twice the ring (the next rings' too), from where the last stopped: a
    // reach of n rings costs log2(n) scans, not n. The classes do not depend on the order they are
    // computed in.
    if (ring + 1 > classified) {
      const int from = classified, to = std::min(rings + 1, std::max(ring + 1, 2 * ring));
      const auto classifySquares = [&](int d) {
        std::vector<std::pair<int, int>> cells;
        for (const Measured& m : measured)
          if (m.hole[d] && !m.filled[d])
            for (int dy = -to; dy <= to; ++dy) {
              const bool inner_row = std::abs(dy) <= from;  // the row's middle was classified before
              for (int dx = -to; dx <= to; dx = (inner_row && dx == -from - 1) ? from + 1 : dx + 1)
                cells.emplace_back(m.cell.ix + dx, m.cell.iy + dy);
            }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        dates[d]->classifyCells(cells);
      };
      forBothDates(options_.threads, classifySquares);
      classified = to;
    }
    parallelFor(ordered.size(), kCellsPerChunk, options_.threads, [&](std::size_t first, std::size_t last) {
      for (std::size_t c = first; c < last; ++c) {
        Measured& m = measured[c];
        const int ix = m.cell.ix, iy = m.cell.iy;
        const Extent& e = ordered[c].second;
        const double lo = e.lo - leaf, hi = e.hi + leaf;
        const double cx = lattice.x0 + (ix + 0.5) * s, cy = lattice.y0 + (iy + 0.5) * s;
        for (int d = 0; d < 2; ++d) {
          if (!m.hole[d] || m.filled[d]) continue;
          // Nor from across a wall: the ground beside a building takes no height from its roof.
          const detail::DateSurface& date = *dates[d];
          const detail::WallCrossing walls = date.wallsAround(ix, iy, ring, lo, hi, 0.25 * s);
          double sum = 0.0, sum2 = 0.0;  // of the ring cells' means, and of their second moments
          double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;  // of the means
          int n = 0;
          std::vector<std::pair<int, int>> rim;  // the ring cells with a height, as offsets
          bool opposite = false;
          for (int dy = -ring; dy <= ring; ++dy)
            for (int dx = -ring; dx <= ring; ++dx) {
              if (std::max(std::abs(dx), std::abs(dy)) != ring) continue;
              if (walls.crosses(cx, cy, cx + dx * s, cy + dy * s)) continue;
              const detail::DateSurface::Height around = date.measure(ix + dx, iy + dy, lo, hi, m.samples);
              // Nor from a ring cell whose surface lies across a wall within it: the roof behind a facade
              // that the cell's corner overhangs, for a hole in front of the facade (a balcony's place,
              // where the earlier date saw nothing: 5 m a cell of false removal on the facade family).
              if (seenAcross(walls, cx, cy, around, ix + dx, iy + dy, m.samples)) continue;
              const double z = around.mean();
              if (std::isnan(z)) continue;
              sum += z, sum2 += around.variance() + z * z, ++n, lowest = std::min(lowest, z), highest = std::max(highest, z);
              for (const auto& [ox, oy] : rim) opposite = opposite || ox * dx + oy * dy < 0;
              rim.emplace_back(dx, dy);
            }
          // A hole is filled from its rim, not from one side of it: ring cells more than a right angle
          // apart round the hole. Cells to one side only (a cluster of outliers in front of a facade the
          // date saw nothing before, 7.9 m up over a balcony's place) extrapolate: the next ring may close it.
          if (n > 0 && opposite) {
            const double z = sum / n;
            *heightsOf(m)[d] = z, m.filled[d] = true, m.fill_range[d][0] = lowest, m.fill_range[d][1] = highest;
            m.spread[d] = std::max(0.0, sum2 / n - z * z);  // the ring's surface about the filled height
          }
        }
      }
    });
  }
  summary.outliers_rejected = reference.outliers() + target.outliers();
  for (Measured& m : measured) {
    m.left_out = (m.hole[0] && !m.filled[0]) || (m.hole[1] && !m.filled[1]);
    m.cell.reference_filled = m.filled[0];
    m.cell.target_filled = m.filled[1];
    if (m.left_out) continue;
    // A date with a hole over the whole cell has a height from its neighbours but none per sample: at
    // the samples the other date does not see either, nothing shows a change (a cell mostly under a
    // roof above the extent, with a hole in the ground beside the building in one date).
    const auto height = heightsOf(m);
    for (int d = 0; d < 2; ++d)
      if (m.filled[1 - d] && !m.filled[d]) *height[d] = m.seen[d] * *height[d] + (1.0 - m.seen[d]) * *height[1 - d];
  }
  int min_ix = std::numeric_limits<int>::max(), min_iy = min_ix, max_ix = std::numeric_limits<int>::min(),
      max_iy = max_ix;
  std::vector<HeightErrors> errors;  // parallel to summary.cells
  for (Measured& m : measured) {
    summary.reference_points_used += m.used[0];
    summary.target_points_used += m.used[1];
    if (m.left_out) {
      ++summary.cells_left_out;
      continue;
    }
    Cell& cell = m.cell;
    cell.height_change = cell.target_height - cell.reference_height;
    summary.cells_filled += (cell.reference_filled || cell.target_filled) ? 1 : 0;
    // A date filled from its ring has one height over the cell: the cell is one block. It did not see the
    // cell: its height could be any of its ring cells' (the roof or the ground beside a hole over a
    // car), and the volumes as much more or less (whole, as the holes' rims).
    if (m.blocks.empty() || cell.reference_filled || cell.target_filled) m.blocks = {Block{1.0, cell.height_change}};
    if (cell.reference_filled || cell.target_filled) {
      const auto range = [&](int d, double h) {
        return m.filled[d] ? std::pair<double, double>{m.fill_range[d][0], m.fill_range[d][1]} : std::pair<double, double>{h, h};
      };
      const auto [r_lo, r_hi] = range(0, cell.reference_height);
      const auto [t_lo, t_hi] = range(1, cell.target_height);
      const double removed = std::max(0.0, -cell.height_change), added = std::max(0.0, cell.height_change);
      m.unseen_more[0] += std::max(0.0, std::max(0.0, r_hi - t_lo) - removed);
      m.unseen_less[0] += std::max(0.0, removed - std::max(0.0, r_lo - t_hi));
      m.unseen_more[1] += std::max(0.0, std::max(0.0, t_hi - r_lo) - added);
      m.unseen_less[1] += std::max(0.0, added - std::max(0.0, t_lo - r_hi));
    }
    summary.cells.push_back(cell);
    errors.push_back({{m.spread[0], m.spread[1]}, {m.used[0], m.used[1]}, {m.filled[0], m.filled[1]},
                      {m.lower_by[0], m.lower_by[1]}, std::move(m.blocks), {m.unseen_more[0], m.unseen_more[1]},
                      {m.unseen_less[0], m.unseen_less[1]}});
    min_ix = std::min(min_ix, cell.ix), max_ix = std::max(max_ix, cell.ix);
    min_iy = std::min(min_iy, cell.iy), max_iy = std::max(max_iy, cell.iy);
  }

  setIntervals(errors, measured_.point_noise_m, summary);
  if (!summary.cells.empty()) {
    for (auto& c : summary.cells) c.ix -= min_ix, c.iy -= min_iy;
    summary.origin = lattice_origin + summary.grid_size * Eigen::Vector2d(min_ix, min_iy);
    summary.nx = max_ix - min_ix + 1;
    summary.ny = max_iy - min_iy + 1;
  }
  reportProgress(options_.progress, "volume: heights", 1.0);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace volchange
