#include "grid_neighbours.h"

#include <volchange/common/parallel_for.h>
#include "floor_to_int.h"
#include "radix_sort.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace volchange::detail {

namespace {

constexpr int kAxisBits = 21;
constexpr int kMaxCellsPerAxis = (1 << kAxisBits) - 1;
/// Points an occupied cell should hold: ring 1 around a surface point then holds a few times k = 13.
constexpr double kPointsPerCell = 6.0;
/// The first guess of a query's reach: the last query's, this much wider (a guess too short costs a
/// second pass over the block; one too long, a longer selection).
constexpr double kGuessWidening = 1.15;

/// FLANN's L2_Simple order: ((0 + dx^2) + dy^2) + dz^2, in float.
float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  float result = 0.0f;
  for (int i = 0; i < 3; ++i) {
    const float diff = a[i] - b[i];
    result += diff * diff;
  }
  return result;
}

}  // namespace

GridNeighbours::GridNeighbours(const std::vector<Eigen::Vector3f>& points, double cell_hint) {
  if (points.empty()) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  origin_ = lo;
  const double span = std::max((hi - lo).maxCoeff(), 1e-6);
  const double smallest = span / (kMaxCellsPerAxis - 1);
  // Points per occupied cell at the hint's size tell the density; on a surface they grow with the
  // square of the cell, hence the square root.
  const double trial = std::max(cell_hint > 0.0 ? cell_hint : span / 256.0, smallest);
  cell_ = trial;
  setAxisBits(span / trial);
  // Only the number of distinct keys is wanted: the bare keys, in 32 bits when they fit, move a quarter
  // of the bytes of (key, index) records through the sort's passes.
  const auto occupiedCells = [&](auto key_type) {
    using TrialKey = decltype(key_type);
    std::vector<TrialKey> keys;  // filled by push_back after a reserve: not zeroed first
    keys.reserve(points.size());
    for (const auto& p : points) keys.push_back(static_cast<TrialKey>(keyOf(cellOf(p))));
    // std::sort's n log n comparisons cost most of the build at 5M points.
    radixSortBy(keys, 3 * axis_bits_, [](TrialKey k) { return static_cast<std::uint64_t>(k); });
    double occupied = 0.0;
    for (std::size_t i = 0; i < keys.size(); ++i) occupied += (i == 0 || keys[i] != keys[i - 1]) ? 1.0 : 0.0;
    return occupied;
  };
  const double occupied = 3 * axis_bits_ <= 32 ? occupiedCells(std::uint32_t{}) : occupiedCells(Key{});
  cell_ = std::clamp(trial * std::sqrt(kPointsPerCell * occupied / points.size()), trial / 64.0, trial * 4.0);
  cell_ = std::max(cell_, smallest);
  for (int a = 0; a < 3; ++a) extent_[a] = static_cast<int>(std::floor((hi[a] - lo[a]) / cell_)) + 1;
  setAxisBits(extent_.maxCoeff());

  std::vector<KeyedIndex> records;
  records.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) records.push_back({keyOf(cellOf(points[i])), static_cast<std::uint32_t>(i)});
  radixSort(records, 3 * axis_bits_);
  index(records, points);
}

GridNeighbours::GridNeighbours(const GridNeighbours& before, const std::vector<Eigen::Vector3f>& points,
                               double cell_hint) {
  const std::size_t old = before.sorted_.size();
  const auto inside = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3i c = before.cellOf(p);
    return (c.array() >= 0).all() && (c.array() < before.extent_.array()).all();
  };
  if (old == 0 || !std::all_of(points.begin() + old, points.end(), inside)) {
    *this = GridNeighbours(points, cell_hint);
    return;
  }
  origin_ = before.origin_, cell_ = before.cell_, extent_ = before.extent_, axis_bits_ = before.axis_bits_;
  std::vector<KeyedIndex> added;
  added.reserve(points.size() - old);
  for (std::size_t i = old; i < points.size(); ++i) added.push_back({keyOf(cellOf(points[i])), static_cast<std::uint32_t>(i)});
  radixSort(added, 3 * axis_bits_);
  // In each cell the old points, then the added ones (higher indices): as one sort of all would order them.
  std::vector<KeyedIndex> records;
  records.reserve(points.size());
  auto next = added.begin();
  for (std::size_t c = 0; c < before.keys_.size(); ++c) {
    const Key key = before.keys_[c];
    for (; next != added.end() && next->key < key; ++next) records.push_back(*next);
    for (std::uint32_t s = before.starts_[c]; s < before.starts_[c + 1]; ++s) records.push_back({key, before.sorted_[s]});
    for (; next != added.end() && next->key == key; ++next) records.push_back(*next);
  }
  records.insert(records.end(), next, added.end());
  index(records, points);
}

void GridNeighbours::index(const std::vector<KeyedIndex>& records, const std::vector<Eigen::Vector3f>& points) {
  sorted_.reserve(records.size());
  sorted_points_.reserve(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    sorted_.push_back(records[i].index);
    sorted_points_.push_back(points[records[i].index]);
    if (i == 0 || records[i].key != records[i - 1].key) {
      keys_.push_back(records[i].key);
      starts_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  starts_.push_back(static_cast<std::uint32_t>(records.size()));
  table_ = decltype(table_)(keys_.size());
  for (std::size_t i = 0; i < keys_.size(); ++i) table_.emplace(keys_[i], {starts_[i], starts_[i + 1]});
}

Eigen::Vector3i GridNeighbours::cellOf(const Eigen::Vector3f& p) const {
  Eigen::Vector3i c;
  // Clamped, then floored (the same cell: the bounds are integers) without std::floor's library call.
  for (int a = 0; a < 3; ++a)
    c[a] = floorToInt(std::clamp((static_cast<double>(p[a]) - origin_[a]) / cell_, -1.0, static_cast<double>(kMaxCellsPerAxis)));
  return c;
}

void GridNeighbours::setAxisBits(double cells) {
  axis_bits_ = 1;
  while (axis_bits_ < kAxisBits && std::ldexp(1.0, axis_bits_) <= cells) ++axis_bits_;
}

GridNeighbours::Key GridNeighbours::keyOf(const Eigen::Vector3i& c) const {
  return (static_cast<Key>(c.x()) << (2 * axis_bits_)) | (static_cast<Key>(c.y()) << axis_bits_) |
         static_cast<Key>(c.z());
}

std::pair<std::uint32_t, std::uint32_t> GridNeighbours::range(const Eigen::Vector3i& c) const {
  if ((c.array() < 0).any() || (c.array() >= extent_.array()).any()) return {0, 0};
  const auto* cell = table_.find(keyOf(c));
  return cell ? *cell : std::pair<std::uint32_t, std::uint32_t>{0, 0};
}

Eigen::Vector3i GridNeighbours::cellOfKey(Key key) const {
  const Key mask = (Key{1} << axis_bits_) - 1;
  return {static_cast<int>(key >> (2 * axis_bits_)), static_cast<int>((key >> axis_bits_) & mask),
          static_cast<int>(key & mask)};
}

void GridNeighbours::offer(const Eigen::Vector3f& query, std::uint32_t begin, std::uint32_t end, int k,
                           std::vector<Neighbour>& best) const {
  for (std::uint32_t j = begin; j < end; ++j) {
    const Neighbour candidate{squaredDistance(query, sorted_points_[j]), sorted_[j]};
    if (static_cast<int>(best.size()) < k)
      best.push_back(candidate);
    else if (candidate < best.back())
      best.back() = candidate;
    else
      continue;
    for (std::size_t i = best.size() - 1; i > 0 && best[i] < best[i - 1]; --i) std::swap(best[i], best[i - 1]);
  }
}

bool GridNeighbours::complete(const Eigen::Vector3f& query, const Eigen::Vector3i& c, int r, int k,
                              const std::vector<Neighbour>& best) const {
  bool everything = true;
  double bound = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    everything = everything && c[a] - r <= 0 && c[a] + r >= extent_[a] - 1;
    const double q = query[a];
    bound = std::min({bound, q - (origin_[a] + (c[a] - r) * cell_), origin_[a] + (c[a] + r + 1) * cell_ - q});
  }
  // The margin covers the float rounding of the squared distances.
  return everything || (static_cast<int>(best.size()) == k && bound > 0.0 &&
                        static_cast<double>(best.back().d2) * (1.0 + 1e-5) < bound * bound);
}

void GridNeighbours::searchFrom(const Eigen::Vector3f& query, const Eigen::Vector3i& c, int first_ring, int k,
                                std::vector<Neighbour>& best) const {
  const Eigen::Vector3d q = query.cast<double>();
  // True when every point of \p cell is farther than the k-th found (the margin covers float rounding).
  const auto beyondBest = [&](const Eigen::Vector3i& cell) {
    if (static_cast<int>(best.size()) < k) return false;
    double gap2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double lo = origin_[a] + cell[a] * cell_, hi = lo + cell_;
      const double gap = std::max({lo - q[a], q[a] - hi, 0.0});
      gap2 += gap * gap;
    }
    return gap2 > static_cast<double>(best.back().d2) * (1.0 + 1e-5);
  };
  for (int r = first_ring;; ++r) {
    // An isolated query far from the rest (an outlier) would walk rings of mostly empty cells: once a
    // ring's block holds more cells than are occupied, scanning the occupied ones is cheaper.
    if (static_cast<double>(2 * r + 1) * (2 * r + 1) * (2 * r + 1) > 8.0 * static_cast<double>(keys_.size())) {
      for (std::size_t i = 0; i < keys_.size(); ++i) {
        const Eigen::Vector3i cell = cellOfKey(keys_[i]);
        if ((cell - c).cwiseAbs().maxCoeff() < r) continue;  // searched already
        if (!beyondBest(cell)) offer(query, starts_[i], starts_[i + 1], k, best);
      }
      return;
    }
    // With k found, only the ring's cells within the box around the k-th found's sphere can hold a
    // nearer point (widened beyond beyondBest's margin: the cells left out are ones it would skip).
    Eigen::Vector3i from = Eigen::Vector3i::Constant(-r), to = Eigen::Vector3i::Constant(r);
    if (static_cast<int>(best.size()) == k) {
      const double reach = std::sqrt(static_cast<double>(best.back().d2) * (1.0 + 1e-5)) * (1.0 + 1e-4);
      for (int a = 0; a < 3; ++a) {
        from[a] = std::max(-r, floorToInt((q[a] - reach - origin_[a]) / cell_) - c[a]);
        to[a] = std::min(r, floorToInt((q[a] + reach - origin_[a]) / cell_) - c[a]);
      }
    }
    for (int dz = from.z(); dz <= to.z(); ++dz)
      for (int dy = from.y(); dy <= to.y(); ++dy) {
        const bool face = std::abs(dz) == r || std::abs(dy) == r;
        for (int dx = from.x(); dx <= to.x(); ++dx) {
          if (!face && std::abs(dx) != r) {  // inside the rings searched before: on to this ring's far side
            dx = r - 1;
            continue;
          }
          const Eigen::Vector3i cell = c + Eigen::Vector3i(dx, dy, dz);
          if (beyondBest(cell)) continue;  // most of a ring: cheaper than looking the cell up
          const auto [begin, end] = range(cell);
          offer(query, begin, end, k, best);
        }
      }
    if (complete(query, c, r, k, best)) return;
  }
}

std::vector<Neighbour> GridNeighbours::nearestOf(const std::vector<std::uint32_t>& queries, int k, int threads) const {
  k = std::min<int>(k, static_cast<int>(sorted_.size()));
  std::vector<Neighbour> out(queries.size() * static_cast<std::size_t>(std::max(k, 0)));
  if (k <= 0 || queries.empty()) return out;
  constexpr std::uint32_t kNotQueried = ~std::uint32_t{0};
  std::vector<std::uint32_t> row_of(sorted_.size(), kNotQueried);
  for (std::size_t r = 0; r < queries.size(); ++r) row_of[queries[r]] = static_cast<std::uint32_t>(r);
  constexpr std::size_t kCellsPerChunk = 512;
  parallelFor(keys_.size(), kCellsPerChunk, threads, [&](std::size_t first, std::size_t last) {
    std::vector<Neighbour> best, pool;
    double last_reach2 = std::numeric_limits<double>::infinity();  // the k-th distance of the last query
    // The points of the cells within one of this cell, coordinate by coordinate: a query's distances
    // to all of them in one loop the compiler vectorises (the same float operations, lane by lane).
    std::vector<float> bx, by, bz, d2s;
    std::vector<std::uint32_t> bindex;
    for (std::size_t i = first; i < last; ++i) {
      if (std::all_of(sorted_.begin() + starts_[i], sorted_.begin() + starts_[i + 1],
                      [&](std::uint32_t j) { return row_of[j] == kNotQueried; }))
        continue;
      const Eigen::Vector3i c = cellOfKey(keys_[i]);
      bx.clear(), by.clear(), bz.clear(), bindex.clear();
      const auto gather = [&](std::pair<std::uint32_t, std::uint32_t> r) {
        for (std::uint32_t p = r.first; p < r.second; ++p) {
          bx.push_back(sorted_points_[p].x()), by.push_back(sorted_points_[p].y()), bz.push_back(sorted_points_[p].z());
          bindex.push_back(sorted_[p]);
        }
      };
      gather({starts_[i], starts_[i + 1]});
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if ((dx | dy | dz) != 0) gather(range(c + Eigen::Vector3i(dx, dy, dz)));
      const std::size_t candidates = bindex.size();
      d2s.resize(candidates);
      // The previous query of this cell, when its nearest all came from this block: they lie within
      // previous_reach of it, so within previous_reach + |step| of the next query, and at least k
      // candidates of the block pass that bound: the k nearest are among them. The bound keeps most of
      // the block out of the selection.
      const Eigen::Vector3f* previous = nullptr;
      double previous_reach = 0.0;
      for (std::uint32_t s = starts_[i]; s < starts_[i + 1]; ++s) {
        const std::uint32_t row = row_of[sorted_[s]];
        if (row == kNotQueried) continue;
        const Eigen::Vector3f& query = sorted_points_[s];
        float bound2 = std::numeric_limits<float>::infinity();
        if (previous) {
          // The margins cover the float rounding of the squared distances.
          const double reach = (previous_reach + (query - *previous).cast<double>().norm()) * (1.0 + 1e-5) + 1e-6;
          bound2 = static_cast<float>(reach * reach);
        }
        // The block's points within the bound, then the k smallest: cheaper than keeping them sorted
        // one by one. A guess first, a little beyond the last query's reach (neighbouring points have
        // about the same): when at least k of the block lie within it, nothing outside it is among the
        // k nearest, and the selection sorts a few tens, not the whole block.
        const float qx = query.x(), qy = query.y(), qz = query.z();
        for (std::size_t j = 0; j < candidates; ++j) {  // squaredDistance's operations, in its order
          const float ex = qx - bx[j], ey = qy - by[j], ez = qz - bz[j];
          d2s[j] = ((0.0f + ex * ex) + ey * ey) + ez * ez;
        }
        const auto within = [&](float limit2) {
          std::size_t n = 0;
          for (std::size_t j = 0; j < candidates; ++j) {  // without a branch: the test is a coin toss
            pool[n] = {d2s[j], bindex[j]};
            n += d2s[j] <= limit2 ? 1 : 0;
          }
          return n;
        };
        pool.resize(candidates);
        const float guess2 = static_cast<float>(kGuessWidening * kGuessWidening * last_reach2);
        std::size_t passing = guess2 < bound2 ? within(guess2) : 0;
        if (passing < static_cast<std::size_t>(k)) passing = within(bound2);
        best.assign(pool.begin(), pool.begin() + static_cast<std::ptrdiff_t>(passing));
        if (static_cast<int>(best.size()) > k) {
          std::nth_element(best.begin(), best.begin() + (k - 1), best.end());
          best.resize(k);
        }
        std::sort(best.begin(), best.end());
        const bool in_block = complete(query, c, 1, k, best);
        if (!in_block) searchFrom(query, c, 2, k, best);
        previous = in_block ? &query : nullptr;
        previous_reach = best.empty() ? 0.0 : std::sqrt(static_cast<double>(best.back().d2));
        last_reach2 = static_cast<int>(best.size()) == k ? static_cast<double>(best.back().d2)
                                                          : std::numeric_limits<double>::infinity();
        std::copy(best.begin(), best.end(), out.begin() + static_cast<std::ptrdiff_t>(row) * k);
      }
    }
  });
  return out;
}

}  // namespace volchange::detail
