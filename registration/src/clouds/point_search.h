#pragma once
// Exact nearest-neighbour queries on a fixed set of float points (nanoflann, kept out of
// every public header).

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace volchange::registration::detail {

class PointSearch {
 public:
  explicit PointSearch(const std::vector<Eigen::Vector3f>& points);
  ~PointSearch();
  PointSearch(const PointSearch&) = delete;
  PointSearch& operator=(const PointSearch&) = delete;

  /// Index of the nearest point and its squared distance; -1 when the set is empty. Thread-safe.
  int nearest(const Eigen::Vector3f& q, float* squared_distance) const;
  /// The k nearest, closest first. Thread-safe.
  void nearestK(const Eigen::Vector3f& q, int k, std::vector<int>& indices, std::vector<float>& sq) const;
  /// Every point within radius. Thread-safe.
  void radius(const Eigen::Vector3f& q, double r, std::vector<int>& indices, std::vector<float>& sq) const;
  std::size_t size() const { return size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t size_ = 0;
};

}  // namespace volchange::registration::detail
