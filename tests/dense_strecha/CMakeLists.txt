# The dense matcher on a real Strecha set with its true cameras (skipped without ../shared).
file(GLOB DENSE_STRECHA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_dense_strecha
  SOURCES ${DENSE_STRECHA_TESTS}
  LIBS volchange_dense_checks volchange_test_support)
