# Stage 2 of the method: dense clouds from registered images (PatchMatch stereo, geometric check, fusion).
file(GLOB_RECURSE DENSE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Public: what densify.h includes (the registration block, Eigen). OpenCV is linked only.
volchange_add_library(dense
  SOURCES ${DENSE_SOURCES}
  PUBLIC_DEPS volchange::common volchange::registration Eigen3::Eigen
  PRIVATE_DEPS ${OpenCV_LIBS} Threads::Threads)
target_include_directories(volchange_dense PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
