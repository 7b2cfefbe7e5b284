file(GLOB_RECURSE COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
volchange_add_library(common
  SOURCES ${COMMON_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS pcl_common ${CMAKE_DL_LIBS})  # pcl_conversion.h's instantiations

# GDAL in a module loaded when a raster is written (volchange/common/geotiff.h): linked into a program, its
# ~110 libraries would load at every start.
add_library(volchange_gdal MODULE gdal/geotiff_writer_module.cpp)
target_link_libraries(volchange_gdal PRIVATE GDAL::GDAL)
set_target_properties(volchange_gdal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/volchange
  CXX_VISIBILITY_PRESET hidden)
volchange_warnings(volchange_gdal)
install(TARGETS volchange_gdal LIBRARY DESTINATION lib/volchange COMPONENT Development)
add_dependencies(volchange_common volchange_gdal)  # whatever links common can write a raster
target_compile_definitions(volchange_common PRIVATE
  VOLCHANGE_MODULE_BUILD_DIR="${CMAKE_BINARY_DIR}/lib/volchange"
  VOLCHANGE_MODULE_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/lib/volchange")
