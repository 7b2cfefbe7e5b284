// DensityChangeDetection's point-type independent part, and its explicit instantiation for the common point
// types: users link them instead of compiling the filter.
#include <volchange/filters/density_change_detection.h>
#include <volchange/filters/impl/density_change_detection.hpp>

#include "median.h"

#include <pcl/impl/instantiate.hpp>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <limits>

namespace volchange::density_change_detail {

namespace {

/// The x, y extent of \p cloud's points.
Eigen::AlignedBox2f extentXY(const PointCloud& cloud) {
  Eigen::AlignedBox2f box;
  for (const Eigen::Vector3f& p : cloud.points) box.extend(p.head<2>());
  return box;
}

/// The points of \p cloud inside \p box, and their indices in \p cloud.
PointCloud inside(const PointCloud& cloud, const Eigen::AlignedBox2f& box, std::vector<std::size_t>& source) {
  PointCloud out;
  out.shift = cloud.shift;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (box.contains(cloud.points[i].head<2>())) {
      out.points.push_back(cloud.points[i]);
      source.push_back(i);
    }
  return out;
}

/// Of \p removed, the median distance to the nearest other removed point, from a sample.
float medianSpacing(const pcl::KdTreeFLANN<pcl::PointXYZ>& tree, const pcl::PointCloud<pcl::PointXYZ>& points) {
  constexpr std::size_t kSamples = 2000;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kSamples);
  std::vector<double> nearest;
  pcl::Indices k(2);
  std::vector<float> d2(2);
  for (std::size_t i = 0; i < points.size(); i += stride)
    if (tree.nearestKSearch(points[i], 2, k, d2) == 2) nearest.push_back(std::sqrt(d2[1]));
  return nearest.empty() ? 0.0f : static_cast<float>(detail::median(std::move(nearest)));
}

/// Marks in \p target_changed the target points revealed by the removal: under a removed reference point
/// (within \p radius in x, y) by more than \p below.
std::size_t markRevealed(const PointCloud& reference, const std::vector<std::uint8_t>& reference_changed,
                         const PointCloud& target, float below, std::vector<std::uint8_t>& target_changed) {
  // The removed points, as PointXYZ with z = 0 for the x, y searches, and in 3D for their spacing.
  auto flat = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto solid = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<float> heights;
  for (std::size_t i = 0; i < reference.size(); ++i)
    if (reference_changed[i]) {
      const Eigen::Vector3f& p = reference.points[i];
      flat->push_back(pcl::PointXYZ(p.x(), p.y(), 0.0f));
      solid->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      heights.push_back(p.z());
    }
  if (flat->size() < 2) return 0;
  pcl::KdTreeFLANN<pcl::PointXYZ> in_plane, in_space;
  in_space.setInputCloud(solid);
  // 0.75 spacings: past the farthest a point of another grid of the same spacing can be from the nearest
  // removed point (0.71, half a diagonal), short of the next row beyond the removed surface's edge (1).
  const float radius = 0.75f * medianSpacing(in_space, *solid);
  if (!(radius > 0.0f)) return 0;
  in_plane.setInputCloud(flat);
  Eigen::AlignedBox2f reach;
  for (const auto& p : *flat) reach.extend(Eigen::Vector2f(p.x, p.y));
  reach.min().array() -= radius;
  reach.max().array() += radius;

  std::size_t revealed = 0;
  pcl::Indices found;
  std::vector<float> d2;
  for (std::size_t i = 0; i < target.size(); ++i) {
    const Eigen::Vector3f& q = target.points[i];
    if (target_changed[i] || !reach.contains(q.head<2>())) continue;
    if (in_plane.radiusSearch(pcl::PointXYZ(q.x(), q.y(), 0.0f), radius, found, d2) <= 0) continue;
    const bool under = std::any_of(found.begin(), found.end(),
                                   [&](pcl::index_t j) { return heights[static_cast<std::size_t>(j)] > q.z() + below; });
    if (under) {
      target_changed[i] = 1;
      ++revealed;
    }
  }
  return revealed;
}

}  // namespace

Verdicts compare(const PointCloud& reference, const PointCloud& target,
                 const HierarchicalOctreeComparator::Options& options) {
  Verdicts v;
  v.reference_changed.assign(reference.size(), 0);
  v.target_changed.assign(target.size(), 0);
  v.target_scores.assign(target.size(), 0.0f);

  // The region both inputs cover: the other input's points beyond a crop are missing data, not change.
  const Eigen::AlignedBox2f common = extentXY(reference).intersection(extentXY(target));
  std::vector<std::size_t> ref_source, tgt_source;
  const PointCloud ref_in = inside(reference, common, ref_source);
  const PointCloud tgt_in = inside(target, common, tgt_source);
  v.reference_outside = reference.size() - ref_in.size();
  v.target_outside = target.size() - tgt_in.size();
  if (ref_in.empty() || tgt_in.empty()) {
    v.summary.warnings.push_back("the reference and the target do not overlap in x, y: nothing compared");
    return v;
  }

  HierarchicalOctreeComparator comparator;
  comparator.setOptions(options);
  comparator.setReferenceCloud(ref_in);
  comparator.setTargetCloud(tgt_in);
  v.summary = comparator.compute();
  v.voxels = comparator.finestChangedVoxels();
  std::vector<std::uint8_t> tgt_changed = comparator.targetChanged();
  v.target_revealed = markRevealed(ref_in, comparator.referenceChanged(), tgt_in,
                                   static_cast<float>(v.summary.surface_distance), tgt_changed);
  for (std::size_t k = 0; k < tgt_source.size(); ++k) {
    v.target_changed[tgt_source[k]] = tgt_changed[k];
    v.target_scores[tgt_source[k]] = comparator.targetScores()[k];
  }
  for (std::size_t k = 0; k < ref_source.size(); ++k) v.reference_changed[ref_source[k]] = comparator.referenceChanged()[k];
  return v;
}

}  // namespace volchange::density_change_detail

// clang-format off
PCL_INSTANTIATE(DensityChangeDetection, (pcl::PointXYZ)(pcl::PointXYZI)(pcl::PointXYZRGB)(pcl::PointXYZRGBA)
                                        (pcl::PointNormal)(pcl::PointXYZRGBNormal)(pcl::PointXYZINormal))
// clang-format on
