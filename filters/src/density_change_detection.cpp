// Explicit instantiation for the common point types: users link them instead of compiling the filter.
#include <volchange/filters/density_change_detection.h>
#include <volchange/filters/impl/density_change_detection.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE(DensityChangeDetection, (pcl::PointXYZ)(pcl::PointXYZI)(pcl::PointXYZRGB)(pcl::PointXYZRGBNormal))
