# The volchange CLI: one file per subcommand (cmd_*.cpp), each registering itself with the dispatcher,
# and the pieces only the CLI needs beside them.
file(GLOB VOLCHANGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/volchange/*.cpp)
add_executable(volchange ${VOLCHANGE_CLI_SOURCES})
target_link_libraries(volchange PRIVATE volchange::common Boost::program_options nlohmann_json::nlohmann_json
  opencv_core opencv_imgproc opencv_imgcodecs)  # opencv: the PNG renderings of `volchange series`
foreach(lib filters registration plugins)
  if(TARGET volchange_${lib})
    target_link_libraries(volchange PRIVATE volchange::${lib})
  endif()
endforeach()
target_compile_definitions(volchange PRIVATE VOLCHANGE_VERSION="${PROJECT_VERSION}")
volchange_warnings(volchange)
install(TARGETS volchange RUNTIME DESTINATION bin)
