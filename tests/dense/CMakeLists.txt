file(GLOB DENSE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_dense
  SOURCES ${DENSE_TESTS}
  LIBS volchange::dense volchange::registration volchange_test_support ${OpenCV_LIBS}
  ONE_PROCESS)  # the rendered scene and its dense cloud are made once for all the tests
add_dependencies(test_dense volchange)  # the CLI test runs it
