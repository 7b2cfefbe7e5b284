# The PCL bridge (volchange/common/pcl_conversion.h): its own suite, so that only it compiles PCL headers.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_pcl_bridge SOURCES ${sources} LIBS volchange::filters volchange_test_support volchange_pcl)
