#pragma once
// The anchors the detection benchmarks measure volchange's detector against, on the same clouds:
// PCL's OctreePointCloudChangeDetector run both ways (the points of each date in voxels the other date
// did not occupy) and cloud-to-cloud nearest-neighbour distance (KdTreeFLANN, both ways). Each is swept
// over its parameter and the best F1 against the truth kept: the most favourable setting for it.

#include <volchange/common/point_cloud.h>
#include <volchange/filters/change_accuracy.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <vector>

namespace volchange::bench {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr toPcl(const PointCloud& cloud);

/// PCL's detector: the points of \p after in voxels that \p before did not occupy.
std::vector<std::uint8_t> pclNewPoints(const PclCloud::Ptr& before, const PclCloud::Ptr& after, double leaf);

/// Distance from every point of \p query to its nearest point of \p cloud.
std::vector<float> nearestDistances(const PclCloud::Ptr& cloud, const PclCloud::Ptr& query);

/// Both dates' flags of one method at one parameter.
struct PairFlags {
  std::vector<std::uint8_t> reference, target;
};

/// The truth (or any labels) of both dates.
struct PairTruth {
  const std::vector<std::uint8_t>& reference;
  const std::vector<std::uint8_t>& target;
};

/// One anchor on one pair: its clouds in PCL, its nearest distances computed once.
class PairAnchors {
 public:
  PairAnchors(const PointCloud& reference, const PointCloud& target);
  PairFlags octree(double leaf) const;
  PairFlags nearest(double threshold) const;

 private:
  PclCloud::Ptr reference_, target_;
  std::vector<float> reference_to_target_, target_to_reference_;
};

struct Best {
  ChangeAccuracy accuracy;
  double parameter = 0.0;
};

ChangeAccuracy accuracyOf(const PairFlags& flags, const PairTruth& truth);
/// The leaf, then the threshold, of best F1 among \p candidates.
Best bestOctree(const PairAnchors& anchors, const PairTruth& truth, const std::vector<double>& leaves);
Best bestNearest(const PairAnchors& anchors, const PairTruth& truth, const std::vector<double>& thresholds);

}  // namespace volchange::bench
