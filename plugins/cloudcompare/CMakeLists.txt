# qVolChange: a CloudCompare 2.11 standard plugin (menu action and -VOLCHANGE command) for Debian's
# CloudCompare. Debian ships the plugin ABI only as binaries, so its headers and ccDefaultPluginInterface.cpp
# are taken from Debian's source package of the installed version, fetched at build time into the build tree.
set(CC_LIB_DIR /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cloudcompare)
set(cc_found OFF)
if(EXISTS /usr/bin/CloudCompare AND EXISTS ${CC_LIB_DIR}/libQCC_DB_LIB.so)
  find_package(Qt5 5.15 QUIET COMPONENTS Core Gui Widgets OpenGL Concurrent)
  find_program(DPKG_SOURCE dpkg-source)
  if(Qt5_FOUND AND DPKG_SOURCE)
    set(cc_found ON)
  endif()
endif()
option(VOLCHANGE_BUILD_CLOUDCOMPARE_PLUGIN "Build qVolChange for the installed CloudCompare" ${cc_found})
if(NOT VOLCHANGE_BUILD_CLOUDCOMPARE_PLUGIN)
  message(STATUS "qVolChange: not built (needs cloudcompare, qtbase5-dev, libqt5opengl5-dev, dpkg-dev: scripts/install-deps.sh)")
  return()
endif()
if(NOT cc_found)
  message(FATAL_ERROR "VOLCHANGE_BUILD_CLOUDCOMPARE_PLUGIN is ON but CloudCompare, Qt5 or dpkg-source is missing")
endif()
if(NOT TARGET volchange_filters)
  message(STATUS "qVolChange: not built yet (volchange::filters has no sources)")
  return()
endif()

# A checkout of the same CloudCompare version can be given instead of the download.
set(VOLCHANGE_CLOUDCOMPARE_SOURCE_DIR "" CACHE PATH "CloudCompare 2.11 sources (empty: Debian's source package, fetched at build time)")
if(VOLCHANGE_CLOUDCOMPARE_SOURCE_DIR)
  set(cc_src ${VOLCHANGE_CLOUDCOMPARE_SOURCE_DIR})
  add_custom_target(cloudcompare_source)
else()
  set(cc_fetch_dir ${CMAKE_CURRENT_BINARY_DIR}/cloudcompare-source)
  set(cc_src ${cc_fetch_dir}/src)
  add_custom_command(OUTPUT ${cc_fetch_dir}/stamp ${cc_src}/plugins/ccDefaultPluginInterface.cpp
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fetch_cloudcompare_source.sh ${cc_fetch_dir} ${cc_fetch_dir}/stamp
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fetch_cloudcompare_source.sh
    COMMENT "Fetching the CloudCompare headers from Debian's source package"
    VERBATIM)
  add_custom_target(cloudcompare_source DEPENDS ${cc_fetch_dir}/stamp)
endif()

add_library(QVOLCHANGE_PLUGIN MODULE
  qVolChange.cpp VolChangeCommand.cpp VolChangeDialog.cpp CloudBridge.cpp qVolChange.qrc
  ${cc_src}/plugins/ccDefaultPluginInterface.cpp)
set_source_files_properties(${cc_src}/plugins/ccDefaultPluginInterface.cpp PROPERTIES GENERATED ON)
add_dependencies(QVOLCHANGE_PLUGIN cloudcompare_source)
set_target_properties(QVOLCHANGE_PLUGIN PROPERTIES AUTOMOC ON AUTORCC ON PREFIX lib
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/cloudcompare/plugins)
# Debian's CloudCompare is built with float scalars.
target_compile_definitions(QVOLCHANGE_PLUGIN PRIVATE SCALAR_TYPE_FLOAT QT_NO_DEBUG)
target_include_directories(QVOLCHANGE_PLUGIN SYSTEM PRIVATE
  ${cc_src}/CC/include ${cc_src}/libs/qCC_db ${cc_src}/libs/qCC_io ${cc_src}/libs/CCFbo/include
  ${cc_src}/libs/qCC_glWindow ${cc_src}/plugins ${cc_src}/common)
target_link_libraries(QVOLCHANGE_PLUGIN PRIVATE
  ${CC_LIB_DIR}/libCC_CORE_LIB.so ${CC_LIB_DIR}/libQCC_DB_LIB.so ${CC_LIB_DIR}/libQCC_IO_LIB.so
  Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Concurrent
  volchange::filters)
target_link_options(QVOLCHANGE_PLUGIN PRIVATE -Wl,--exclude-libs,ALL -Wl,-rpath,${CC_LIB_DIR})
volchange_warnings(QVOLCHANGE_PLUGIN)
install(TARGETS QVOLCHANGE_PLUGIN LIBRARY DESTINATION lib/cloudcompare/plugins)
