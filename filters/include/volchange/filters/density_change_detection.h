#pragma once
/// \file
/// HierarchicalOctreeComparator as a PCL filter: keeps the points of the input (target) cloud that
/// changed with respect to a reference cloud.
///
/// \code
///   volchange::DensityChangeDetection<pcl::PointXYZ> detect;
///   detect.setInputCloud(date2);          // the target
///   detect.setReferenceCloud(date1);
///   pcl::PointCloud<pcl::PointXYZ> changed;
///   detect.filter(changed);               // setNegative(true): the unchanged points instead
///   const std::vector<float>& score = detect.getScores();  // per input point
/// \endcode
///
/// PCL clouds carry local coordinates: the filter works on them as they are (no shift). Non-finite
/// points are ignored and never returned as changed. setIndices() restricts the target points compared.

#include <volchange/filters/hierarchical_octree_comparator.h>

#include <pcl/filters/filter_indices.h>

#include <cstdint>
#include <vector>

namespace volchange {

template <typename PointT>
class DensityChangeDetection : public pcl::FilterIndices<PointT> {
 public:
  using PointCloud = typename pcl::FilterIndices<PointT>::PointCloud;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Ptr = pcl::shared_ptr<DensityChangeDetection<PointT>>;
  using ConstPtr = pcl::shared_ptr<const DensityChangeDetection<PointT>>;

  explicit DensityChangeDetection(bool extract_removed_indices = false)
      : pcl::FilterIndices<PointT>(extract_removed_indices) {
    this->filter_name_ = "DensityChangeDetection";
  }

  /// The earlier date. Required.
  void setReferenceCloud(const PointCloudConstPtr& reference) { reference_ = reference; }
  PointCloudConstPtr getReferenceCloud() const { return reference_; }

  /// The comparator's options (documented in hierarchical_octree_comparator.h; the defaults are chosen
  /// from the data). Throws volchange::Error when invalid.
  void setOptions(const HierarchicalOctreeComparator::Options& options);
  const HierarchicalOctreeComparator::Options& getOptions() const { return options_; }
  /// Shorthands for the options most often set.
  void setLeafSize(double metres) { options_.leaf_size = metres; }
  void setThreshold(double threshold) { options_.threshold = threshold; }
  void setMinComponent(int voxels) { options_.min_component = voxels; }
  void setThreads(int threads) { options_.threads = threads; }

  /// After filter(): per input point, the change score D of its deepest examined node (0 elsewhere).
  const std::vector<float>& getScores() const { return scores_; }
  /// After filter(): per input point, 1 when changed.
  const std::vector<std::uint8_t>& getChanged() const { return changed_; }
  /// After filter(): per reference point, 1 when changed (the reference's removed points).
  const std::vector<std::uint8_t>& getReferenceChanged() const { return reference_changed_; }
  /// After filter(): the comparator's summary and finest changed voxels.
  const HierarchicalOctreeComparator::Summary& getSummary() const { return summary_; }
  const ChangedVoxels& getChangedVoxels() const { return voxels_; }

 protected:
  using pcl::FilterIndices<PointT>::applyFilter;
  void applyFilter(pcl::Indices& indices) override;

 private:
  PointCloudConstPtr reference_;
  HierarchicalOctreeComparator::Options options_;
  HierarchicalOctreeComparator::Summary summary_;
  ChangedVoxels voxels_;
  std::vector<float> scores_;
  std::vector<std::uint8_t> changed_;
  std::vector<std::uint8_t> reference_changed_;
};

}  // namespace volchange

#ifdef PCL_NO_PRECOMPILE
#include <volchange/filters/impl/density_change_detection.hpp>
#endif
