// The explicit instantiations that pcl_conversion.h declares extern, so that its users do not compile them.
#include <volchange/common/pcl_conversion.h>

namespace volchange {

#define VOLCHANGE_PCL_CONVERSION_INSTANTIATE(T)                           \
  template void toPcl<T>(const PointCloud&, pcl::PointCloud<T>&);         \
  template void fromPcl<T>(const pcl::PointCloud<T>&, const Eigen::Vector3d&, PointCloud&);
VOLCHANGE_PCL_CONVERSION_TYPES(VOLCHANGE_PCL_CONVERSION_INSTANTIATE)
#undef VOLCHANGE_PCL_CONVERSION_INSTANTIATE

}  // namespace volchange
