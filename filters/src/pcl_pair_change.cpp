// The instantiations that pcl_pair_change.h declares extern, so that its users do not compile them.
#include <volchange/filters/pcl_pair_change.h>

namespace volchange {

#define VOLCHANGE_PCL_PAIR_INSTANTIATE(T)                                                                  \
  template PairChange comparePair<T>(const pcl::PointCloud<T>&, const pcl::PointCloud<T>&,                 \
                                     const Eigen::Vector3d&, const PairChangeOptions&);                    \
  template VolumeFromChangedVoxels::Summary volumeFromChangedVoxels<T>(                                    \
      const pcl::PointCloud<T>&, const pcl::PointCloud<T>&, const ChangedVoxels&, const Eigen::Vector3d&, \
      const VolumeFromChangedVoxels::Options&);
VOLCHANGE_PCL_POINT_TYPES(VOLCHANGE_PCL_PAIR_INSTANTIATE)
#undef VOLCHANGE_PCL_PAIR_INSTANTIATE

}  // namespace volchange
