#include "clouds/point_search.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

namespace volchange::registration::detail {

struct PointSearch::Impl {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
};

PointSearch::PointSearch(const std::vector<Eigen::Vector3f>& points) : impl_(std::make_unique<Impl>()) {
  size_ = points.size();
  if (points.empty()) return;
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) (*cloud)[i].getVector3fMap() = points[i];
  // Sorted results make every caller independent of FLANN's internal order.
  impl_->tree.setSortedResults(true);
  impl_->tree.setInputCloud(cloud);
}

PointSearch::~PointSearch() = default;

int PointSearch::nearest(const Eigen::Vector3f& q, float* squared_distance) const {
  if (size_ == 0) return -1;
  pcl::PointXYZ p(q.x(), q.y(), q.z());
  std::vector<int> idx(1);
  std::vector<float> sq(1);
  if (impl_->tree.nearestKSearch(p, 1, idx, sq) < 1) return -1;
  if (squared_distance) *squared_distance = sq[0];
  return idx[0];
}

void PointSearch::nearestK(const Eigen::Vector3f& q, int k, std::vector<int>& indices,
                           std::vector<float>& sq) const {
  indices.clear();
  sq.clear();
  if (size_ == 0) return;
  pcl::PointXYZ p(q.x(), q.y(), q.z());
  impl_->tree.nearestKSearch(p, k, indices, sq);
}

void PointSearch::radius(const Eigen::Vector3f& q, double r, std::vector<int>& indices,
                         std::vector<float>& sq) const {
  indices.clear();
  sq.clear();
  if (size_ == 0) return;
  pcl::PointXYZ p(q.x(), q.y(), q.z());
  impl_->tree.radiusSearch(p, r, indices, sq);
}

}  // namespace volchange::registration::detail
