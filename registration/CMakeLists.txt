# Stage 1 of the method: image registration (src/images) and, for cloud-only users, cloud alignment and
# accuracy reports (src/clouds).
file(GLOB_RECURSE REGISTRATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(REGISTRATION_SOURCES)
  set(registration_deps volchange::common volchange_pcl)
  if(TARGET volchange_filters)
    list(APPEND registration_deps volchange::filters)
  endif()
  volchange_add_library(registration
    SOURCES ${REGISTRATION_SOURCES}
    PUBLIC_DEPS ${registration_deps}
    PRIVATE_DEPS Ceres::ceres ${OpenCV_LIBS} PkgConfig::EXIV2 Threads::Threads nlohmann_json::nlohmann_json
                 nanoflann::nanoflann)
  target_include_directories(volchange_registration PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
endif()
