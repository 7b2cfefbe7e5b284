#pragma once
/// \file
/// HierarchicalOctreeComparator as a PCL filter: keeps the points of the input (target) cloud that
/// changed with respect to a reference cloud.
///
/// \code
///   volchange::DensityChangeDetection<pcl::PointXYZ> detect(true);  // true: also the removed indices
///   detect.setInputCloud(date2);                  // the target
///   detect.setReferenceCloud(date1);
///   pcl::PointCloud<pcl::PointXYZ> changed;
///   detect.filter(changed);                       // the target's changed points
///   const pcl::Indices& gone = detect.getRemovedReferenceIndices();  // the reference's removed points
///   const pcl::IndicesConstPtr unchanged = detect.getRemovedIndices(); // what filter() left out
///   // volchange/filters/pcl_pair_change.h: the volumes of the changed voxels, on the same clouds
///   double removed_m3 = volchange::volumeFromChangedVoxels(*date1, *date2, detect.getChangedVoxels(),
///                                                          Eigen::Vector3d::Zero()).removed_m3;
/// \endcode
///
/// What filter() returns, as PCL's filters do: the input (target) points, or their indices, that changed:
///  - added surfaces: the target's points where the reference saw free space (a new heap, a new roof);
///  - removed surfaces: the target's points revealed where they stood, i.e. the target points under a
///    removed reference point (within 0.75 of the removed points' median spacing in x, y, and lower by more
///    than the surface distance: the ground a removed box stood on, a slab under a demolished storey).
///    Where the target saw nothing there, nothing of the target shows the removal: the removed reference
///    points themselves are the second output, getRemovedReferenceIndices() (indices into the reference);
///  - setNegative(true): the complement among the indices compared (the unchanged target points);
///  - the constructor's extract_removed_indices and getRemovedIndices(): the indices of the input that
///    filter() did not return (PCL's meaning: of the input, not of the reference);
///  - setKeepOrganized(true): filter(cloud) returns the whole input with the points not returned set to
///    setUserFilterValue()'s value (NaN by default), PCL's convention;
///  - non-finite points are never returned, and never compared.
///
/// Indices: setIndices() restricts the target points compared, setReferenceIndices() the reference ones.
/// The comparison is limited to the region both inputs cover, the intersection of their x, y extents (of
/// the indexed finite points): a crop of one input (pcl::PassThrough or pcl::CropBox on x or y, passed by
/// indices or as a cropped cloud) never makes the other input's points beyond it change. Heights are never
/// limited (a removed tower is higher than all of the target). Crop both inputs alike for other shapes.
///
/// PCL clouds carry local coordinates: the filter works on them as they are (no shift; volumes and voxels
/// are in the same local frame). Instantiated for pcl::PointXYZ, PointXYZI, PointXYZRGB, PointXYZRGBA,
/// PointNormal, PointXYZRGBNormal and PointXYZINormal; for another point type with x, y, z, define
/// PCL_NO_PRECOMPILE before including this header (the implementation is then compiled in the user's code).

#include <volchange/filters/hierarchical_octree_comparator.h>

#include <pcl/filters/filter_indices.h>

#include <cstdint>
#include <vector>

namespace volchange {

namespace density_change_detail {

/// The point-type independent part of DensityChangeDetection::applyFilter (compiled once): the common region,
/// the comparison, and the revealed target points.
struct Verdicts {
  HierarchicalOctreeComparator::Summary summary;
  ChangedVoxels voxels;
  std::vector<std::uint8_t> reference_changed, target_changed;  ///< per point given; target: changed or revealed
  std::vector<float> target_scores;
  std::size_t target_revealed = 0;                               ///< of target_changed, the revealed points
  std::size_t reference_outside = 0, target_outside = 0;         ///< points outside the common region
};
Verdicts compare(const PointCloud& reference, const PointCloud& target,
                 const HierarchicalOctreeComparator::Options& options);

}  // namespace density_change_detail

template <typename PointT>
class DensityChangeDetection : public pcl::FilterIndices<PointT> {
 public:
  using PointCloud = typename pcl::FilterIndices<PointT>::PointCloud;
  using PointCloudConstPtr = typename PointCloud::ConstPtr;
  using Ptr = pcl::shared_ptr<DensityChangeDetection<PointT>>;
  using ConstPtr = pcl::shared_ptr<const DensityChangeDetection<PointT>>;

  /// \p extract_removed_indices: fill getRemovedIndices() (the input points filter() leaves out).
  explicit DensityChangeDetection(bool extract_removed_indices = false)
      : pcl::FilterIndices<PointT>(extract_removed_indices) {
    this->filter_name_ = "DensityChangeDetection";
  }

  /// The earlier date. Required.
  void setReferenceCloud(const PointCloudConstPtr& reference) { reference_ = reference; }
  PointCloudConstPtr getReferenceCloud() const { return reference_; }
  /// The reference points compared (all when unset or null), as setIndices() for the input.
  void setReferenceIndices(const pcl::IndicesConstPtr& indices) { reference_indices_ = indices; }
  pcl::IndicesConstPtr getReferenceIndices() const { return reference_indices_; }

  /// The comparator's options (documented in hierarchical_octree_comparator.h; the defaults are chosen
  /// from the data). Throws volchange::Error when invalid.
  void setOptions(const HierarchicalOctreeComparator::Options& options);
  const HierarchicalOctreeComparator::Options& getOptions() const { return options_; }
  /// Shorthands for the options most often set.
  void setLeafSize(double metres) { options_.leaf_size = metres; }
  void setThreshold(double threshold) { options_.threshold = threshold; }
  void setMinComponent(int voxels) { options_.min_component = voxels; }
  void setThreads(int threads) { options_.threads = threads; }

  /// After filter(): the reference points found removed (indices into the reference cloud, ascending):
  /// the removal's second output, beside the revealed target points filter() returns.
  const pcl::Indices& getRemovedReferenceIndices() const { return removed_reference_; }
  /// After filter(): per input point, the change score D of its deepest examined node (0 elsewhere).
  const std::vector<float>& getScores() const { return scores_; }
  /// After filter(): per input point, 1 when changed (added, or revealed by a removal): what filter()
  /// returns without setNegative.
  const std::vector<std::uint8_t>& getChanged() const { return changed_; }
  /// After filter(): per reference point, 1 when removed.
  const std::vector<std::uint8_t>& getReferenceChanged() const { return reference_changed_; }
  /// After filter(): the comparator's summary and finest changed voxels (local frame of the clouds).
  const HierarchicalOctreeComparator::Summary& getSummary() const { return summary_; }
  const ChangedVoxels& getChangedVoxels() const { return voxels_; }
  /// After filter(): of getChanged(), the target points revealed by a removal.
  std::size_t getRevealedCount() const { return revealed_; }

 protected:
  using pcl::FilterIndices<PointT>::applyFilter;
  void applyFilter(pcl::Indices& indices) override;

 private:
  PointCloudConstPtr reference_;
  pcl::IndicesConstPtr reference_indices_;
  HierarchicalOctreeComparator::Options options_;
  HierarchicalOctreeComparator::Summary summary_;
  ChangedVoxels voxels_;
  std::vector<float> scores_;
  std::vector<std::uint8_t> changed_;
  std::vector<std::uint8_t> reference_changed_;
  pcl::Indices removed_reference_;
  std::size_t revealed_ = 0;
};

}  // namespace volchange

#ifdef PCL_NO_PRECOMPILE
#include <volchange/filters/impl/density_change_detection.hpp>
#endif
