# volchange_add_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...] [BUILD_ONLY_DEPS ...]
#                       [LINK_FILE_DEPS ...])
# Makes the static library volchange_NAME (alias volchange::NAME), with its public headers in
# NAME/include, warnings on, and registers it for install and export (install component Development).
# What a user of the installed package must find is what the exported interface names, so:
#  - PUBLIC_DEPS: used by the public headers (on the user's compile line);
#  - PRIVATE_DEPS: linked only (a static library's private dependencies are still on the user's link line,
#    as $<LINK_ONLY:...>: volchangeConfig.cmake finds them);
#  - BUILD_ONLY_DEPS: header-only libraries used by the sources: nothing to link, left out of the export;
#  - LINK_FILE_DEPS: imported targets whose own interface would drag in what this library does not use
#    (pcl_features links PCL's 2d, hence VTK, hence MPI): the build links the target, the installed
#    package names its library file only.
function(volchange_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;BUILD_ONLY_DEPS;LINK_FILE_DEPS" ${ARGN})
  set(target volchange_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(volchange::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  foreach(dep ${ARG_BUILD_ONLY_DEPS})
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${dep}>)
  endforeach()
  foreach(dep ${ARG_LINK_FILE_DEPS})
    get_target_property(file ${dep} IMPORTED_LOCATION_RELEASE)
    if(NOT file)
      get_target_property(file ${dep} IMPORTED_LOCATION)
    endif()
    if(NOT file)
      message(FATAL_ERROR "volchange_add_library(${name}): ${dep} has no library file")
    endif()
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:${dep}>)
    target_link_libraries(${target} INTERFACE $<INSTALL_INTERFACE:$<LINK_ONLY:${file}>>)
  endforeach()
  volchange_warnings(${target})
  install(TARGETS ${target} EXPORT volchangeTargets ARCHIVE DESTINATION lib COMPONENT Development
                                                   LIBRARY DESTINATION lib COMPONENT Development)
  install(DIRECTORY include/ DESTINATION include COMPONENT Development)
endfunction()

function(volchange_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()

# volchange_add_test_suite(NAME SOURCES ... LIBS ... [ONE_PROCESS]): one GoogleTest executable per
# library, each test registered with ctest. ONE_PROCESS registers the executable as a single ctest test,
# for suites whose fixtures are expensive and shared by their tests (ctest runs each discovered test in a
# process of its own, which would rebuild the fixture every time). Link volchange_test_support for temp
# folders, ../shared and the CLI.
function(volchange_add_test_suite name)
  cmake_parse_arguments(ARG "ONE_PROCESS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  volchange_warnings(${name})
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    # A suite in one process is the longest single test: a high COST makes ctest start it first on a fresh
    # build (no timing history yet) instead of leaving it as the tail of a parallel run.
    set_tests_properties(${name} PROPERTIES TIMEOUT 900 COST 10000)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
  endif()
endfunction()
