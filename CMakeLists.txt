cmake_minimum_required(VERSION 3.25)
project(volchange VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Volumetric change detection between repeated 3D surveys")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries also go into plugins
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(VOLCHANGE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VOLCHANGE_BUILD_BENCH "Build the benchmarks in bench/" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(VolchangeDependencies)
include(VolchangeTargets)

add_subdirectory(common)
add_subdirectory(sample_data)
add_subdirectory(filters)
add_subdirectory(registration)
add_subdirectory(dense)
add_subdirectory(plugins)
add_subdirectory(apps)
if(VOLCHANGE_BUILD_TESTS OR VOLCHANGE_BUILD_BENCH)
  add_subdirectory(tests/support/strecha)  # the Strecha sets, for the tests and the benches alike
  add_subdirectory(tests/support/dense_checks)  # the dense matcher's checks on them
endif()
if(VOLCHANGE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VOLCHANGE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(VolchangePackage)
