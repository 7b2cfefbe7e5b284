# `volchange run` as a user runs it, on a survey rendered here through known cameras (these tests start
# build/bin/volchange).
file(GLOB RUN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_run
  SOURCES ${RUN_TESTS}
  LIBS volchange::registration volchange_test_support ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  ONE_PROCESS)  # the survey is rendered once for all the tests
add_dependencies(test_run volchange)
