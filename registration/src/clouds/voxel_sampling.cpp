#include "clouds/voxel_sampling.h"

#include <volchange/common/parallel_for.h>
#include "clouds/point_search.h"

#include <volchange/common/error.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>

namespace volchange::registration::detail {

namespace {

constexpr int kBitsPerAxis = 21;  // 2^21 voxels per axis: 100 km at 5 cm

/// Every point's voxel key, in the points' order.
std::vector<std::uint64_t> voxelKeys(const std::vector<Eigen::Vector3f>& points, double voxel) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) throw Error("voxel size must be positive, got " + std::to_string(voxel));
  if (points.size() > std::numeric_limits<std::uint32_t>::max()) throw Error("cloud too large for voxel sampling");
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double cells = points.empty() ? 0.0 : ((hi - lo).cast<double>() / voxel).maxCoeff();
  if (cells >= double(1u << kBitsPerAxis))
    throw Error("voxel size " + std::to_string(voxel) + " m is too small for a cloud " +
                std::to_string((hi - lo).maxCoeff()) + " m across");
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d c = ((points[i] - lo).cast<double>() / voxel).array().floor();
    keys[i] = (std::uint64_t(c.x()) << (2 * kBitsPerAxis)) | (std::uint64_t(c.y()) << kBitsPerAxis) | std::uint64_t(c.z());
  }
  return keys;
}

/// (voxel key, point index) for every point, sorted by key then index.
std::vector<std::pair<std::uint64_t, std::uint32_t>> sortedKeys(const std::vector<Eigen::Vector3f>& points,
                                                                double voxel) {
  const std::vector<std::uint64_t> key = voxelKeys(points, voxel);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keys[i] = {key[i], std::uint32_t(i)};
  std::sort(keys.begin(), keys.end());
  return keys;
}

template <typename PerVoxel>
void forEachVoxel(const std::vector<std::pair<std::uint64_t, std::uint32_t>>& keys, PerVoxel&& fn) {
  for (std::size_t b = 0; b < keys.size();) {
    std::size_t e = b;
    while (e < keys.size() && keys[e].first == keys[b].first) ++e;
    fn(b, e);
    b = e;
  }
}

}  // namespace

std::vector<std::size_t> voxelRepresentatives(const std::vector<Eigen::Vector3f>& points, double voxel) {
  const auto keys = sortedKeys(points, voxel);
  std::vector<std::size_t> out;
  forEachVoxel(keys, [&](std::size_t b, std::size_t e) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t k = b; k < e; ++k) c += points[keys[k].second].cast<double>();
    c /= double(e - b);
    std::size_t best = keys[b].second;
    double best_d = std::numeric_limits<double>::max();
    for (std::size_t k = b; k < e; ++k) {
      const double d = (points[keys[k].second].cast<double>() - c).squaredNorm();
      if (d < best_d) best_d = d, best = keys[k].second;
    }
    out.push_back(best);
  });
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Eigen::Vector3f> voxelCentroids(const std::vector<Eigen::Vector3f>& points, double voxel) {
  const auto keys = sortedKeys(points, voxel);
  std::vector<Eigen::Vector3f> out;
  forEachVoxel(keys, [&](std::size_t b, std::size_t e) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t k = b; k < e; ++k) c += points[keys[k].second].cast<double>();
    out.push_back((c / double(e - b)).cast<float>());
  });
  return out;
}

std::size_t occupiedVoxelCount(const std::vector<Eigen::Vector3f>& points, double voxel) {
  // The keys alone: half the bytes to sort of (key, index) pairs, and the same count.
  std::vector<std::uint64_t> keys = voxelKeys(points, voxel);
  std::sort(keys.begin(), keys.end());
  return std::size_t(std::unique(keys.begin(), keys.end()) - keys.begin());
}

double voxelForCount(const std::vector<Eigen::Vector3f>& points, std::size_t target_count, double min_voxel) {
  if (points.size() <= target_count) return min_voxel;
  // On a surface the occupied-voxel count falls as 1/edge^2; two corrections from that law land within
  // a few per cent of the target whatever the scene's shape.
  double voxel = std::max(min_voxel, 1e-6);
  std::size_t count = occupiedVoxelCount(points, voxel);
  for (int round = 0; round < 3 && count > target_count; ++round) {
    voxel *= std::sqrt(double(count) / double(target_count));
    count = occupiedVoxelCount(points, voxel);
  }
  return std::max(voxel, min_voxel);
}

double medianSpacing(const std::vector<Eigen::Vector3f>& points, int threads, std::size_t max_probes) {
  if (points.size() < 2) return 0.0;
  const PointSearch search(points);
  const std::size_t stride = std::max<std::size_t>(1, points.size() / max_probes);
  const std::size_t probes = (points.size() + stride - 1) / stride;
  std::vector<double> d(probes, 0.0);
  parallelForEach(probes, 512, threads, [&](std::size_t k) {
    std::vector<int> idx;
    std::vector<float> sq;
    search.nearestK(points[k * stride], 2, idx, sq);
    d[k] = sq.size() > 1 ? std::sqrt(double(sq[1])) : 0.0;
  });
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

}  // namespace volchange::registration::detail
