#include "clouds/point_search.h"

#include <nanoflann.hpp>

#include <cstdint>
#include <utility>

namespace volchange::registration::detail {

namespace {

/// nanoflann reads the points where they are: no copy into a PCL cloud.
struct PointsAdaptor {
  const std::vector<Eigen::Vector3f>* points;
  std::size_t kdtree_get_point_count() const { return points->size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*points)[i][int(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>, PointsAdaptor, 3,
                                                 std::uint32_t>;

}  // namespace

// nanoflann rather than PCL's KdTreeFLANN: Debian's FLANN opens an OpenMP team on every single-point
// query, and with the queries already spread over parallelFor's threads that team's set-up and spinning
// took more CPU than the search itself (perf on the building-crop alignment: 15% in libgomp, 21% in
// the kernel's futex paths).
struct PointSearch::Impl {
  explicit Impl(const std::vector<Eigen::Vector3f>& p)
      : points(p), adaptor{&points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {
    tree.buildIndex();
  }
  std::vector<Eigen::Vector3f> points;  // owned: callers may let theirs go
  PointsAdaptor adaptor;
  Tree tree;
};

PointSearch::PointSearch(const std::vector<Eigen::Vector3f>& points) {
  size_ = points.size();
  if (!points.empty()) impl_ = std::make_unique<Impl>(points);
}

PointSearch::~PointSearch() = default;

int PointSearch::nearest(const Eigen::Vector3f& q, float* squared_distance) const {
  if (size_ == 0) return -1;
  std::uint32_t index = 0;
  float sq = 0.0f;
  if (impl_->tree.knnSearch(q.data(), 1, &index, &sq) < 1) return -1;
  if (squared_distance) *squared_distance = sq;
  return int(index);
}

void PointSearch::nearestK(const Eigen::Vector3f& q, int k, std::vector<int>& indices,
                           std::vector<float>& sq) const {
  indices.clear();
  sq.clear();
  if (size_ == 0 || k <= 0) return;
  thread_local std::vector<std::uint32_t> found;
  found.resize(std::size_t(k));
  sq.resize(std::size_t(k));
  const std::size_t n = impl_->tree.knnSearch(q.data(), std::size_t(k), found.data(), sq.data());
  sq.resize(n);
  indices.assign(found.begin(), found.begin() + std::ptrdiff_t(n));
}

void PointSearch::radius(const Eigen::Vector3f& q, double r, std::vector<int>& indices,
                         std::vector<float>& sq) const {
  indices.clear();
  sq.clear();
  if (size_ == 0) return;
  thread_local std::vector<std::pair<std::uint32_t, float>> found;
  found.clear();
  // Sorted by distance, so every caller is independent of the tree's internal order.
  impl_->tree.radiusSearch(q.data(), float(r * r), found, nanoflann::SearchParams(32, 0.0f, true));
  indices.reserve(found.size());
  sq.reserve(found.size());
  for (const auto& [i, d] : found) indices.push_back(int(i)), sq.push_back(d);
}

}  // namespace volchange::registration::detail
