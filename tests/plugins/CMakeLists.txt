# The plugin host against fixture plugins (one per failure), the volchange plugins against the library
# calls they wrap, the CLI's `plugins` command, and qVolChange inside the real CloudCompare.
set(fixture_dir ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(fixtures missing_entry:fixtures/missing_entry.c wrong_abi:fixtures/wrong_abi.c failing:fixtures/failing.c
             translate:fixtures/translate.cpp)
set(fixture_targets)
foreach(f ${fixtures})
  string(REPLACE ":" ";" f ${f})
  list(GET f 0 name)
  list(GET f 1 source)
  volchange_add_plugin(fixture_${name} SOURCES ${source} OUTPUT_DIRECTORY ${fixture_dir})
  list(APPEND fixture_targets volchange_plugin_fixture_${name})
endforeach()

file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_plugins SOURCES ${sources}
  LIBS volchange::plugins volchange_test_support nlohmann_json::nlohmann_json GTest::gmock)
target_compile_definitions(test_plugins PRIVATE VOLCHANGE_TEST_FIXTURE_DIR="${fixture_dir}"
  VOLCHANGE_PLUGIN_BUILD_DIR="${VOLCHANGE_PLUGIN_BUILD_DIR}")
add_dependencies(test_plugins volchange ${fixture_targets})
if(TARGET volchange_plugin_detect)
  target_link_libraries(test_plugins PRIVATE volchange::filters)
  add_dependencies(test_plugins volchange_plugin_detect volchange_plugin_volume)
endif()
if(TARGET QVOLCHANGE_PLUGIN)
  target_compile_definitions(test_plugins PRIVATE VOLCHANGE_QVOLCHANGE_PLUGIN="$<TARGET_FILE:QVOLCHANGE_PLUGIN>")
  add_dependencies(test_plugins QVOLCHANGE_PLUGIN)
else()
  target_compile_definitions(test_plugins PRIVATE VOLCHANGE_QVOLCHANGE_PLUGIN="")
endif()
