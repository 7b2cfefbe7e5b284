# Stage 2 and 3 of the method: change detection on the octree, and volumes from the changed voxels.
file(GLOB_RECURSE FILTERS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(FILTERS_SOURCES)
  volchange_add_library(filters
    SOURCES ${FILTERS_SOURCES}
    PUBLIC_DEPS volchange::common Eigen3::Eigen pcl_filters octomap  # PCL: common, filters and what they bring
    PRIVATE_DEPS Threads::Threads)
endif()
