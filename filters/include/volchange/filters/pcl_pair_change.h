#pragma once
/// \file
/// comparePair and VolumeFromChangedVoxels on pcl::PointCloud<PointT>: the whole pair, or the volumes of a
/// DensityChangeDetection's changed voxels, without converting the clouds first.
///
/// PCL point types hold float coordinates: survey coordinates (UTM, national grids) do not fit in them to
/// the centimetre. Hold the clouds in a local frame, global = local + \p shift, and pass that shift (the
/// same for both dates): results stay in the local frame, and the shift is what the GeoTIFF writer and the
/// reports need to give global coordinates back. Clouds already local to the site: Eigen::Vector3d::Zero().
///
/// \code
///   #include <volchange/filters/pcl_pair_change.h>
///   pcl::PointCloud<pcl::PointXYZ>::Ptr before = ..., after = ...;   // local coordinates
///   const Eigen::Vector3d shift(500000.0, 4200000.0, 0.0);              // what was subtracted
///   volchange::PairChange change = volchange::comparePair(*before, *after, shift, {});
///   std::cout << change.volume.BriefReport() << "\n";
///   volchange::writeHeightChangeGeoTiff("dh.tif", change.volume, shift);
///
///   // or after a DensityChangeDetection on the same clouds:
///   volchange::VolumeFromChangedVoxels::Summary v =
///       volchange::volumeFromChangedVoxels(*before, *after, detect.getChangedVoxels(), shift);
/// \endcode
///
/// Non-finite points (organised clouds) are left out; the per-point outputs of PairChange still have one
/// entry per input point (0 for those). Instantiated for the point types DensityChangeDetection is (x, y, z
/// only are read); the templates are in this header, so any other point type with x, y, z works too.

#include <volchange/filters/pair_change.h>
#include <volchange/filters/volume_from_changed_voxels.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace volchange {

namespace pcl_pair_detail {

/// The finite points of \p in, local to \p shift, and the index in \p in of each.
template <typename PointT>
PointCloud finitePoints(const pcl::PointCloud<PointT>& in, const Eigen::Vector3d& shift, std::vector<std::size_t>& source) {
  PointCloud out;
  out.shift = shift;
  out.points.reserve(in.size());
  source.reserve(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    const PointT& p = in[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    out.points.emplace_back(p.x, p.y, p.z);
    source.push_back(i);
  }
  return out;
}

template <typename T>
std::vector<T> spread(const std::vector<T>& values, const std::vector<std::size_t>& source, std::size_t n) {
  std::vector<T> out(n, T{});
  for (std::size_t k = 0; k < source.size(); ++k) out[source[k]] = values[k];
  return out;
}

}  // namespace pcl_pair_detail

/// comparePair (pair_change.h) on PCL clouds local to \p shift. Throws volchange::Error on invalid options
/// or input (as comparePair does: empty clouds, no finite point).
template <typename PointT>
PairChange comparePair(const pcl::PointCloud<PointT>& reference, const pcl::PointCloud<PointT>& target,
                       const Eigen::Vector3d& shift, const PairChangeOptions& options) {
  std::vector<std::size_t> ref_source, tgt_source;
  const PointCloud ref = pcl_pair_detail::finitePoints(reference, shift, ref_source);
  const PointCloud tgt = pcl_pair_detail::finitePoints(target, shift, tgt_source);
  PairChange r = comparePair(ref, tgt, options);
  r.reference_changed = pcl_pair_detail::spread(r.reference_changed, ref_source, reference.size());
  r.reference_scores = pcl_pair_detail::spread(r.reference_scores, ref_source, reference.size());
  r.target_changed = pcl_pair_detail::spread(r.target_changed, tgt_source, target.size());
  r.target_scores = pcl_pair_detail::spread(r.target_scores, tgt_source, target.size());
  return r;
}

/// VolumeFromChangedVoxels (volume_from_changed_voxels.h) on PCL clouds local to \p shift, for the finest
/// changed voxels of a comparison of the same clouds (DensityChangeDetection::getChangedVoxels(),
/// PairChange::voxels). Throws volchange::Error on invalid options or input.
template <typename PointT>
VolumeFromChangedVoxels::Summary volumeFromChangedVoxels(const pcl::PointCloud<PointT>& reference,
                                                         const pcl::PointCloud<PointT>& target,
                                                         const ChangedVoxels& voxels, const Eigen::Vector3d& shift,
                                                         const VolumeFromChangedVoxels::Options& options = {}) {
  std::vector<std::size_t> ref_source, tgt_source;
  const PointCloud ref = pcl_pair_detail::finitePoints(reference, shift, ref_source);
  const PointCloud tgt = pcl_pair_detail::finitePoints(target, shift, tgt_source);
  VolumeFromChangedVoxels volume;
  volume.setOptions(options);
  volume.setReferenceCloud(ref);
  volume.setTargetCloud(tgt);
  volume.setChangedVoxels(voxels);
  return volume.compute();
}

// Compiled once in volchange_filters for the common point types.
#define VOLCHANGE_PCL_PAIR_EXTERN(T)                                                                             \
  extern template PairChange comparePair<T>(const pcl::PointCloud<T>&, const pcl::PointCloud<T>&,                \
                                            const Eigen::Vector3d&, const PairChangeOptions&);                   \
  extern template VolumeFromChangedVoxels::Summary volumeFromChangedVoxels<T>(                                   \
      const pcl::PointCloud<T>&, const pcl::PointCloud<T>&, const ChangedVoxels&, const Eigen::Vector3d&,        \
      const VolumeFromChangedVoxels::Options&);
#define VOLCHANGE_PCL_POINT_TYPES(X)                                                                              \
  X(pcl::PointXYZ) X(pcl::PointXYZI) X(pcl::PointXYZRGB) X(pcl::PointXYZRGBA) X(pcl::PointNormal)                \
  X(pcl::PointXYZRGBNormal) X(pcl::PointXYZINormal)
VOLCHANGE_PCL_POINT_TYPES(VOLCHANGE_PCL_PAIR_EXTERN)
#undef VOLCHANGE_PCL_PAIR_EXTERN

}  // namespace volchange
