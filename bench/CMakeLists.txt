# Timed comparisons against the anchors, one folder per stage; never part of the test suite, and not
# built by default: `make bench` (the target `benchmarks`) builds them all.
add_custom_target(benchmarks)
file(GLOB bench_folders LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(folder ${bench_folders})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder} EXCLUDE_FROM_ALL)
    get_property(folder_targets DIRECTORY ${folder} PROPERTY BUILDSYSTEM_TARGETS)
    if(folder_targets)
      add_dependencies(benchmarks ${folder_targets})
    endif()
  endif()
endforeach()
