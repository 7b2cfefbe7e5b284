file(GLOB SCENE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_scene SOURCES ${SCENE_TEST_SOURCES} LIBS volchange::scene volchange_test_support)
target_compile_definitions(test_scene PRIVATE VOLCHANGE_MAKE_SCENE="$<TARGET_FILE:volchange-make-scene>")
add_dependencies(test_scene volchange-make-scene)
