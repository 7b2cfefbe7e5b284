# The CLI as a user runs it: these tests start build/bin/volchange.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(sources)
  volchange_add_test_suite(test_cli SOURCES ${sources} LIBS volchange_test_support nlohmann_json::nlohmann_json)
  add_dependencies(test_cli volchange)
endif()
