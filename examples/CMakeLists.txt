# volchange's examples, as a user's own project builds them against the installed package:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<volchange's install prefix>
#   cmake --build build-examples && build-examples/pcl_chain
# A plain C++ project: find_package(volchange) is all it needs (it finds PCL's common and filters, OctoMap,
# Eigen and, for volchange::registration, Ceres, OpenCV and exiv2 by itself).
cmake_minimum_required(VERSION 3.16)
project(volchange_examples CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(volchange 0.1 REQUIRED)

# PassThrough -> VoxelGrid -> DensityChangeDetection -> volume, on PCL clouds.
add_executable(pcl_chain pcl_chain.cpp)
target_link_libraries(pcl_chain PRIVATE volchange::filters)

# The change octree with OctoMap's own API: iterate it, write it, read it back.
add_executable(octomap_change_tree octomap_change_tree.cpp)
target_link_libraries(octomap_change_tree PRIVATE volchange::filters)

# A registered date written as a COLMAP text model and read back as the next date's fixed reference.
add_executable(colmap_round_trip colmap_round_trip.cpp)
target_link_libraries(colmap_round_trip PRIVATE volchange::registration)
