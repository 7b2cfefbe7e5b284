# One GoogleTest executable per folder: tests/<folder>/*.cpp becomes test_<folder>. A folder with its
# own CMakeLists.txt (calling volchange_add_test_suite with the libraries it needs) is added as it is;
# any other folder is a suite linking volchange::common.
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

file(GLOB test_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder ${test_folders})
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${folder} OR folder STREQUAL "support")
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  else()
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    if(sources)
      volchange_add_test_suite(test_${folder} SOURCES ${sources} LIBS volchange::common volchange_test_support)
    endif()
  endif()
endforeach()
