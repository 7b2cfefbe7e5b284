# The dense matcher's checks on real images with true cameras, for the bench (bench/dense) and the test
# (tests/dense_strecha): a Strecha set's true block, cloud-to-cloud distances, a painted object's plane
# distance and coverage, and the surfaces it hides.
add_library(volchange_dense_checks STATIC dense_checks.cpp)
target_include_directories(volchange_dense_checks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(volchange_dense_checks PUBLIC volchange_strecha_support volchange::dense volchange::filters
  PRIVATE nanoflann::nanoflann)
volchange_warnings(volchange_dense_checks)
