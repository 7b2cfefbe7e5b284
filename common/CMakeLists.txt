volchange_add_library(common
  SOURCES
    src/atomic_file.cpp
    src/cloud_io.cpp
    src/coordinate_shift.cpp
    src/las_io.cpp
    src/pcd_io.cpp
    src/ply_io.cpp
    src/point_cloud.cpp
    src/progress.cpp
    src/xyz_io.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS volchange_pcl)
