#include "anchors.h"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/octree/octree_pointcloud_changedetector.h>

#include <cmath>

namespace volchange::bench {

PclCloud::Ptr toPcl(const PointCloud& cloud) {
  auto out = pcl::make_shared<PclCloud>();
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i)
    (*out)[i] = pcl::PointXYZ(cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z());
  return out;
}

std::vector<std::uint8_t> pclNewPoints(const PclCloud::Ptr& before, const PclCloud::Ptr& after, double leaf) {
  pcl::octree::OctreePointCloudChangeDetector<pcl::PointXYZ> octree(leaf);
  octree.setInputCloud(before);
  octree.addPointsFromInputCloud();
  octree.switchBuffers();
  octree.setInputCloud(after);
  octree.addPointsFromInputCloud();
  pcl::Indices fresh;
  octree.getPointIndicesFromNewVoxels(fresh);
  std::vector<std::uint8_t> flags(after->size(), 0);
  for (const auto i : fresh) flags[static_cast<std::size_t>(i)] = 1;
  return flags;
}

std::vector<float> nearestDistances(const PclCloud::Ptr& cloud, const PclCloud::Ptr& query) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  std::vector<float> out(query->size());
  pcl::Indices index(1);
  std::vector<float> d2(1);
  for (std::size_t i = 0; i < query->size(); ++i) {
    tree.nearestKSearch((*query)[i], 1, index, d2);
    out[i] = std::sqrt(d2[0]);
  }
  return out;
}

PairAnchors::PairAnchors(const PointCloud& reference, const PointCloud& target)
    : reference_(toPcl(reference)), target_(toPcl(target)) {
  reference_to_target_ = nearestDistances(target_, reference_);
  target_to_reference_ = nearestDistances(reference_, target_);
}

PairFlags PairAnchors::octree(double leaf) const {
  return {pclNewPoints(target_, reference_, leaf), pclNewPoints(reference_, target_, leaf)};
}

PairFlags PairAnchors::nearest(double threshold) const {
  PairFlags f;
  f.reference.resize(reference_to_target_.size());
  f.target.resize(target_to_reference_.size());
  for (std::size_t i = 0; i < f.reference.size(); ++i) f.reference[i] = reference_to_target_[i] > threshold;
  for (std::size_t i = 0; i < f.target.size(); ++i) f.target[i] = target_to_reference_[i] > threshold;
  return f;
}

ChangeAccuracy accuracyOf(const PairFlags& flags, const PairTruth& truth) {
  ChangeAccuracy a;
  a.add(flags.reference, truth.reference);
  a.add(flags.target, truth.target);
  return a;
}

namespace {
template <typename Flags>
Best best(const Flags& flags, const PairTruth& truth, const std::vector<double>& candidates) {
  Best b;
  for (const double c : candidates) {
    const ChangeAccuracy a = accuracyOf(flags(c), truth);
    if (a.f1() > b.accuracy.f1() || b.parameter == 0.0) b = {a, c};
  }
  return b;
}
}  // namespace

Best bestOctree(const PairAnchors& anchors, const PairTruth& truth, const std::vector<double>& leaves) {
  return best([&](double leaf) { return anchors.octree(leaf); }, truth, leaves);
}

Best bestNearest(const PairAnchors& anchors, const PairTruth& truth, const std::vector<double>& thresholds) {
  return best([&](double t) { return anchors.nearest(t); }, truth, thresholds);
}

}  // namespace volchange::bench
