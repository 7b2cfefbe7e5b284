# One GoogleTest executable per library folder: tests/<folder>/*.cpp.
include(GoogleTest)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "GoogleTest not found: run scripts/install-deps.sh (package libgtest-dev)")
endif()

add_library(volchange_test_support STATIC support/test_support.cpp)
target_include_directories(volchange_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(volchange_test_support PUBLIC volchange::common GTest::gtest)
target_compile_definitions(volchange_test_support PUBLIC
  VOLCHANGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  VOLCHANGE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  VOLCHANGE_BINARY_DIR="${PROJECT_BINARY_DIR}")

file(GLOB COMMON_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
volchange_add_test_suite(test_common SOURCES ${COMMON_TEST_SOURCES} LIBS volchange::common volchange_test_support)

file(GLOB CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(CLI_TEST_SOURCES)
  volchange_add_test_suite(test_cli SOURCES ${CLI_TEST_SOURCES} LIBS volchange_test_support)
  add_dependencies(test_cli volchange)
endif()
