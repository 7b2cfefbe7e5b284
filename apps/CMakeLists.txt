# The volchange CLI: one file per subcommand (cmd_*.cpp), each registering itself with the dispatcher,
# and the pieces only the CLI needs beside them. Two executables, so that a command starts without
# loading libraries it does not use (PCL's registration with VTK, OpenCV's image codecs with GDAL: some
# 200 shared libraries, 0.3 s before main):
#  - volchange-full: every command (every apps/volchange/*.cpp);
#  - volchange: the commands listed below, linked --as-needed; it runs any other command by executing
#    volchange-full beside it, and lists them in its help from their VOLCHANGE_COMMAND lines.
set(cli_dir ${CMAKE_CURRENT_SOURCE_DIR}/volchange)
set(light_commands cmd_detect.cpp cmd_info.cpp cmd_convert.cpp cmd_plugins.cpp)
file(GLOB full_sources CONFIGURE_DEPENDS ${cli_dir}/*.cpp)
list(TRANSFORM light_commands PREPEND ${cli_dir}/)

add_library(volchange_cli_shared OBJECT ${cli_dir}/command_line.cpp ${cli_dir}/detect_pair.cpp ${light_commands})
target_link_libraries(volchange_cli_shared PUBLIC volchange::common volchange::filters volchange::plugins
  Boost::program_options nlohmann_json::nlohmann_json)
volchange_warnings(volchange_cli_shared)

set(shared_sources ${cli_dir}/main.cpp ${cli_dir}/command_line.cpp ${cli_dir}/detect_pair.cpp ${light_commands})
list(REMOVE_ITEM full_sources ${shared_sources})
add_executable(volchange-full ${cli_dir}/main.cpp ${full_sources})
target_link_libraries(volchange-full PRIVATE volchange_cli_shared volchange::registration volchange::dense
  opencv_core opencv_imgproc opencv_imgcodecs)  # opencv: the PNG renderings of `volchange series`
target_compile_definitions(volchange-full PRIVATE VOLCHANGE_VERSION="${PROJECT_VERSION}")
volchange_warnings(volchange-full)

# The commands volchange hands to volchange-full, extracted from their sources whenever those change.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc "-DSOURCES=${full_sources}"
          -P ${cli_dir}/forwarded_commands.cmake
  DEPENDS ${full_sources} ${cli_dir}/forwarded_commands.cmake
  COMMENT "Listing the commands of volchange-full" VERBATIM)

add_executable(volchange ${cli_dir}/main.cpp ${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc)
target_link_libraries(volchange PRIVATE volchange_cli_shared)
target_link_options(volchange PRIVATE -Wl,--as-needed)
target_include_directories(volchange PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(volchange PRIVATE VOLCHANGE_VERSION="${PROJECT_VERSION}"
  VOLCHANGE_FORWARD_TO="volchange-full")
add_dependencies(volchange volchange-full)  # useless without it: build both whenever volchange is asked for
volchange_warnings(volchange)
install(TARGETS volchange volchange-full RUNTIME DESTINATION bin)
