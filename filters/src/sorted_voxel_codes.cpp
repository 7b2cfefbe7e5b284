#include "sorted_voxel_codes.h"

#include <volchange/common/error.h>
#include <volchange/common/parallel_for.h>

#include <algorithm>
#include <string>

namespace volchange::detail {

/// The box around \p points, which must be finite: the first point with a non-finite coordinate is
/// named. Fixed chunks in parallel, each with its own box and first bad point: the same whatever the threads.
Box finiteBox(const std::vector<Eigen::Vector3f>& points, const char* which, int threads) {
  const std::size_t chunks = (points.size() + kPointsPerChunk - 1) / kPointsPerChunk;
  std::vector<Box> boxes(chunks);
  std::vector<std::size_t> first_bad(chunks, points.size());
  parallelFor(points.size(), kPointsPerChunk, threads, [&](std::size_t b, std::size_t e) {
    Box& box = boxes[b / kPointsPerChunk];
    for (std::size_t i = b; i < e; ++i) {
      if (!points[i].allFinite()) {
        first_bad[b / kPointsPerChunk] = i;
        return;
      }
      box.lo = box.lo.cwiseMin(points[i]);
      box.hi = box.hi.cwiseMax(points[i]);
    }
  });
  Box box;
  for (std::size_t c = 0; c < chunks; ++c) {
    if (first_bad[c] < points.size())
      throw Error(std::string(which) + " cloud: point " + std::to_string(first_bad[c]) + " has a non-finite coordinate");
    box.extend(boxes[c]);
  }
  return box;
}

/// Points quantised to the depth-15 voxels of the cube, sorted by Morton code (ties in input order).
std::vector<KeyedIndex> sortedCodes(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3d& cube_min,
                                    double cube_size, int threads) {
  std::vector<KeyedIndex> records(points.size());
  const double inverse_cell = static_cast<double>(1 << kMaxKeyDepth) / cube_size;
  const double max_key = (1 << kMaxKeyDepth) - 1;
  parallelFor(points.size(), kPointsPerChunk, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Eigen::Vector3d k =
          ((points[i].cast<double>() - cube_min) * inverse_cell).array().max(0.0).min(max_key);  // floored by the cast: non-negative
      records[i] = {mortonEncode(static_cast<std::uint32_t>(k.x()), static_cast<std::uint32_t>(k.y()),
                                         static_cast<std::uint32_t>(k.z())),
                    static_cast<std::uint32_t>(i)};
    }
  });
  radixSort(records, 3 * kMaxKeyDepth);
  return records;
}

/// Whether the median point count of the occupied voxels of \p depth is at least \p k: whether at most
/// half of them hold fewer, counted from the runs of equal codes over the sorted points (materialising
/// each depth's voxels cost 7% of a run). Fixed chunks of points count the runs that start in them,
/// in parallel: integer sums, the same whatever the threads.
bool medianVoxelCountAtLeast(const std::vector<KeyedIndex>& sorted, int depth, std::size_t k, int threads) {
  const int shift = 3 * (kMaxKeyDepth - depth);
  const std::size_t n = sorted.size();
  const std::size_t chunks = (n + kPointsPerChunk - 1) / kPointsPerChunk;
  std::vector<std::size_t> voxels(chunks, 0), fewer(chunks, 0);
  parallelFor(n, kPointsPerChunk, threads, [&](std::size_t first, std::size_t last) {
    // The runs that start in [first, last), the last one followed to its end in the next chunks.
    std::size_t v = 0, f = 0, begin = 0;
    bool open = false;
    std::uint64_t previous = first > 0 ? sorted[first - 1].key >> shift : 0;
    for (std::size_t i = first; i < last; ++i) {
      const std::uint64_t code = sorted[i].key >> shift;
      if (i == 0 || code != previous) {
        if (open) ++v, f += i - begin < k;
        begin = i;
        open = true;
      }
      previous = code;
    }
    if (open) {
      std::size_t end = last;
      while (end < n && (sorted[end].key >> shift) == previous) ++end;
      ++v, f += end - begin < k;
    }
    voxels[first / kPointsPerChunk] = v;
    fewer[first / kPointsPerChunk] = f;
  });
  std::size_t total = 0, total_fewer = 0;
  for (std::size_t c = 0; c < chunks; ++c) total += voxels[c], total_fewer += fewer[c];
  // The median, the smallest count c with more than voxels / 2 counts up to c, is at least k when the
  // counts under k are not more than voxels / 2.
  return total > 0 && total_fewer <= total / 2;
}

/// [begin, end) of the points of node \p code at \p depth in a sorted code array.
std::pair<std::size_t, std::size_t> pointRange(const std::vector<KeyedIndex>& sorted, std::uint64_t code, int depth) {
  const int shift = 3 * (kMaxKeyDepth - depth);
  const std::uint64_t lo = code << shift, hi = (code + 1) << shift;
  const auto cmp = [](const KeyedIndex& r, std::uint64_t v) { return r.key < v; };
  const auto b = std::lower_bound(sorted.begin(), sorted.end(), lo, cmp);
  const auto e = std::lower_bound(b, sorted.end(), hi, cmp);
  return {static_cast<std::size_t>(b - sorted.begin()), static_cast<std::size_t>(e - sorted.begin())};
}


/// Occupied voxels of \p depth with both dates' counts, in Morton order: the code range cut into fixed
/// slices at the reference's points, each slice's two runs of points merged on its own (in parallel),
/// the slices' voxels concatenated in order.
std::vector<Cell> mergeCells(const std::vector<KeyedIndex>& ref, const std::vector<KeyedIndex>& tgt, int depth,
                             int threads) {
  constexpr std::size_t kSlices = 64;
  std::vector<std::uint64_t> bounds{0};
  for (std::size_t j = 1; j < kSlices && !ref.empty(); ++j)
    bounds.push_back(codeAtDepth(ref[j * ref.size() / kSlices].key, depth));
  bounds.push_back(UINT64_MAX);  // above every code
  const auto firstAtOrAbove = [depth](const std::vector<KeyedIndex>& sorted, std::uint64_t code) {
    return static_cast<std::size_t>(
        std::lower_bound(sorted.begin(), sorted.end(), code,
                         [depth](const KeyedIndex& r, std::uint64_t c) { return codeAtDepth(r.key, depth) < c; }) -
        sorted.begin());
  };
  std::vector<std::vector<Cell>> slices(bounds.size() - 1);
  parallelFor(slices.size(), 1, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t s = b; s < e; ++s) {
      std::size_t i = firstAtOrAbove(ref, bounds[s]), j = firstAtOrAbove(tgt, bounds[s]);
      const std::size_t i_end = firstAtOrAbove(ref, bounds[s + 1]), j_end = firstAtOrAbove(tgt, bounds[s + 1]);
      std::vector<Cell>& cells = slices[s];
      while (i < i_end || j < j_end) {
        const std::uint64_t ci = i < i_end ? codeAtDepth(ref[i].key, depth) : UINT64_MAX;
        const std::uint64_t cj = j < j_end ? codeAtDepth(tgt[j].key, depth) : UINT64_MAX;
        Cell cell{std::min(ci, cj), 0, 0};
        while (i < i_end && codeAtDepth(ref[i].key, depth) == cell.code) ++i, ++cell.reference;
        while (j < j_end && codeAtDepth(tgt[j].key, depth) == cell.code) ++j, ++cell.target;
        cells.push_back(cell);
      }
    }
  });
  std::vector<Cell> cells;
  for (const auto& slice : slices) cells.insert(cells.end(), slice.begin(), slice.end());
  return cells;
}

}  // namespace volchange::detail
