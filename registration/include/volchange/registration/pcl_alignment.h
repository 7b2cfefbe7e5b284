#pragma once
/// \file
/// The change-robust cloud alignment (change_robust_alignment.h) on pcl::PointCloud<PointT>.
///
/// PCL point types hold float coordinates: survey coordinates (UTM, national grids) do not fit in them to
/// the centimetre. Each cloud is held in a local frame, global = local + its shift, and the shifts are
/// passed explicitly (double): the dates may have been shifted differently. The transform is found and
/// applied in double; the aligned target comes back local to the reference's shift (AlignmentResult::origin).
///
/// \code
///   #include <volchange/registration/pcl_alignment.h>
///   namespace reg = volchange::registration;
///   reg::AlignmentOptions options;
///   options.max_offset = 20.0;                                   // consumer-GPS dates
///   reg::AlignmentResult r = reg::alignToReference(*date1, shift1, *date2, shift2, options);
///   pcl::PointCloud<pcl::PointXYZ> date2_aligned;                  // local to shift1
///   reg::applyAlignment(*date2, shift2, r, date2_aligned);
///   Eigen::Matrix4d global = r.global().matrix();                  // on global coordinates
/// \endcode
///
/// Non-finite points are left out of the fit and stay non-finite. Instantiated for pcl::PointXYZ, PointXYZI,
/// PointXYZRGB, PointXYZRGBA, PointNormal, PointXYZRGBNormal and PointXYZINormal; the templates are in this
/// header, so any other point type with x, y, z works too.

#include <volchange/registration/change_robust_alignment.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/type_traits.h>

#include <cmath>

namespace volchange::registration {

namespace pcl_alignment_detail {

template <typename PointT>
PointCloud finitePoints(const pcl::PointCloud<PointT>& in, const Eigen::Vector3d& shift) {
  PointCloud out;
  out.shift = shift;
  out.points.reserve(in.size());
  for (const PointT& p : in)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) out.points.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace pcl_alignment_detail

/// alignToReference (change_robust_alignment.h) on PCL clouds: \p reference local to \p reference_shift,
/// \p target local to \p target_shift. The result's transform maps the target onto the reference in the
/// reference's local frame (AlignmentResult::origin = reference_shift); global() maps global coordinates.
/// Throws volchange::Error as alignToReference does (no overlap, a degenerate scene, ...).
template <typename PointT>
AlignmentResult alignToReference(const pcl::PointCloud<PointT>& reference, const Eigen::Vector3d& reference_shift,
                                 const pcl::PointCloud<PointT>& target, const Eigen::Vector3d& target_shift,
                                 const AlignmentOptions& options = {}) {
  const PointCloud ref = pcl_alignment_detail::finitePoints(reference, reference_shift);
  const PointCloud tgt = pcl_alignment_detail::finitePoints(target, target_shift);
  return alignToReference(ref, tgt, options);
}

/// \p target (local to \p target_shift) moved by \p alignment, in double, into \p out (replaced) local to
/// alignment.origin (the reference's shift); normals rotated when PointT has them, every other field copied.
template <typename PointT>
void applyAlignment(const pcl::PointCloud<PointT>& target, const Eigen::Vector3d& target_shift,
                    const AlignmentResult& alignment, pcl::PointCloud<PointT>& out) {
  // target local -> reference local in one map: y - origin = T'(x - target_shift).
  const SimilarityTransform local = alignment.global().rebased(target_shift, alignment.origin);
  out = target;
  for (PointT& p : out) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    const Eigen::Vector3d y = local(Eigen::Vector3d(p.x, p.y, p.z));
    p.x = static_cast<float>(y.x());
    p.y = static_cast<float>(y.y());
    p.z = static_cast<float>(y.z());
    if constexpr (pcl::traits::has_normal_v<PointT>) {
      const Eigen::Vector3d n = local.rotation * Eigen::Vector3d(p.normal_x, p.normal_y, p.normal_z);
      p.normal_x = static_cast<float>(n.x());
      p.normal_y = static_cast<float>(n.y());
      p.normal_z = static_cast<float>(n.z());
    }
  }
}

// Compiled once in volchange_registration for the common point types.
#define VOLCHANGE_PCL_ALIGNMENT_EXTERN(T)                                                                     \
  extern template AlignmentResult alignToReference<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&,    \
                                                      const pcl::PointCloud<T>&, const Eigen::Vector3d&,    \
                                                      const AlignmentOptions&);                             \
  extern template void applyAlignment<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&,                 \
                                         const AlignmentResult&, pcl::PointCloud<T>&);
#define VOLCHANGE_PCL_ALIGNMENT_TYPES(X)                                                                      \
  X(pcl::PointXYZ) X(pcl::PointXYZI) X(pcl::PointXYZRGB) X(pcl::PointXYZRGBA) X(pcl::PointNormal)            \
  X(pcl::PointXYZRGBNormal) X(pcl::PointXYZINormal)
VOLCHANGE_PCL_ALIGNMENT_TYPES(VOLCHANGE_PCL_ALIGNMENT_EXTERN)
#undef VOLCHANGE_PCL_ALIGNMENT_EXTERN

}  // namespace volchange::registration
