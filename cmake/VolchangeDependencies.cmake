# Every third-party package the build uses, found once, all from Debian 12. The installed package does not
# include this file: volchangeConfig.cmake finds only what its targets' interfaces name.
# Debian's VTK config (pulled in by PCL's io, which only the tests and benchmarks use) wants MPI::MPI_C:
# find MPI first.
find_package(MPI QUIET COMPONENTS C)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# In dependency order: PCL gives a component the link interface of those found before it only.
find_package(PCL 1.12 REQUIRED COMPONENTS common kdtree octree search sample_consensus filters features io registration)
find_package(octomap REQUIRED)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(GDAL REQUIRED)
find_package(nanoflann REQUIRED)  # header-only kd-tree (libnanoflann-dev): no OpenMP team per query, unlike Debian's FLANN
find_package(PkgConfig REQUIRED)
pkg_check_modules(EXIV2 REQUIRED IMPORTED_TARGET exiv2)  # exiv2 0.27 ships no CMake config
find_package(Threads REQUIRED)
find_package(GTest)

# The libraries link PCL's component targets (pcl_common, pcl_filters, ...: each carries only its own
# headers and libraries). volchange_pcl is all of PCL's variables, io and its VTK included, for the tests
# and benchmarks only: it is never installed.
if(NOT TARGET volchange_pcl)
  add_library(volchange_pcl INTERFACE)
  target_include_directories(volchange_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(volchange_pcl INTERFACE ${PCL_LIBRARIES})
  target_compile_definitions(volchange_pcl INTERFACE ${PCL_DEFINITIONS})
endif()
