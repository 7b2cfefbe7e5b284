# Stage 1 of the method: image registration (src/images) and, for cloud-only users, cloud alignment and
# accuracy reports (src/clouds).
file(GLOB_RECURSE REGISTRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(REGISTRATION_SOURCES)
  # Public: what its headers include (Eigen, PCL's point cloud for pcl_alignment.h). The rest is linked
  # only: Ceres, OpenCV and exiv2 never reach the user's compile line.
  volchange_add_library(registration
    SOURCES ${REGISTRATION_SOURCES}
    PUBLIC_DEPS volchange::common Eigen3::Eigen pcl_common
    PRIVATE_DEPS volchange::filters pcl_kdtree Ceres::ceres ${OpenCV_LIBS} PkgConfig::EXIV2 Threads::Threads
    BUILD_ONLY_DEPS nlohmann_json::nlohmann_json nanoflann::nanoflann
    LINK_FILE_DEPS pcl_features)
  target_include_directories(volchange_registration PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
