// The instantiations that pcl_alignment.h declares extern, so that its users do not compile them.
#include <volchange/registration/pcl_alignment.h>

namespace volchange::registration {

#define VOLCHANGE_PCL_ALIGNMENT_INSTANTIATE(T)                                                        \
  template AlignmentResult alignToReference<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&,    \
                                               const pcl::PointCloud<T>&, const Eigen::Vector3d&,    \
                                               const AlignmentOptions&);                             \
  template void applyAlignment<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&, const AlignmentResult&, \
                                  pcl::PointCloud<T>&);
VOLCHANGE_PCL_ALIGNMENT_TYPES(VOLCHANGE_PCL_ALIGNMENT_INSTANTIATE)
#undef VOLCHANGE_PCL_ALIGNMENT_INSTANTIATE

}  // namespace volchange::registration
