# volchange_add_library(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Makes the static library volchange_NAME (alias volchange::NAME), with its public headers in
# NAME/include, warnings on, and registers it for install and export.
function(volchange_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target volchange_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(volchange::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  volchange_warnings(${target})
  install(TARGETS ${target} EXPORT volchangeTargets ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
  install(DIRECTORY include/ DESTINATION include)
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
