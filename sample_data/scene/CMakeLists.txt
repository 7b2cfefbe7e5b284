# The synthetic demolition scene: library volchange::scene and the volchange-make-scene program.
file(GLOB SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
volchange_add_library(scene
  SOURCES ${SCENE_SOURCES}
  PUBLIC_DEPS volchange::common
  BUILD_ONLY_DEPS nlohmann_json::nlohmann_json)

add_executable(volchange-make-scene make_scene.cpp)
target_link_libraries(volchange-make-scene PRIVATE volchange::scene Boost::program_options)
volchange_warnings(volchange-make-scene)
install(TARGETS volchange-make-scene RUNTIME DESTINATION bin)
