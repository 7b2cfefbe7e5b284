# The PCL bridge (volchange/common/pcl_conversion.h) and the components in PCL pipelines (issue 21): its own
# suite, so that only it compiles PCL headers.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_pcl_bridge SOURCES ${sources} LIBS volchange::filters volchange::registration volchange_test_support volchange_pcl)
