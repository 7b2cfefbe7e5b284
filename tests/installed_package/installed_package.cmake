# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DCXX_COMPILER=...] [-DCOMPILER_LAUNCHER=ccache]
#       -P installed_package.cmake
# Fails (FATAL_ERROR, with the step's output) when the package does not install, the examples do not
# configure, build or run against it alone, the configure step needed MPI or VTK, a compile line of the
# examples names Qt, VTK, OpenCV or GDAL, or the PCL chain's removed volume is off the generated 48 m^3.

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${prefix})
file(MAKE_DIRECTORY ${WORK_DIR})

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --component Development)

# A fresh configure each time (the cache would hide a package that no longer configures); the compiler
# cache keeps the rebuild short.
file(REMOVE_RECURSE ${build})
set(configure_args -S ${SOURCE_DIR}/examples -B ${build} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -Dvolchange_DIR=${prefix}/lib/cmake/volchange)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(COMPILER_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${COMPILER_LAUNCHER})
endif()
run("configure examples/" ${CMAKE_COMMAND} ${configure_args})
foreach(word MPI VTK "Could NOT find" "CMake Warning")
  string(FIND "${out}${err}" "${word}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "configuring examples/ against the package mentions '${word}':\n${out}\n${err}")
  endif()
endforeach()

run("build examples/" ${CMAKE_COMMAND} --build ${build} -j2)

# The user's compile lines: PCL's common and filters, OctoMap, Eigen, volchange; no Qt, VTK, OpenCV or GDAL.
file(READ ${build}/compile_commands.json commands)
string(TOLOWER "${commands}" commands)
foreach(word qt5 vtk opencv gdal)
  string(FIND "${commands}" "${word}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "a compile line of examples/ names ${word}:\n${commands}")
  endif()
endforeach()

run("octomap_change_tree" ${build}/octomap_change_tree ${WORK_DIR}/change_tree.ot)
message(STATUS "octomap_change_tree:\n${out}")
run("colmap_round_trip" ${build}/colmap_round_trip ${WORK_DIR}/colmap_model)
message(STATUS "colmap_round_trip:\n${out}")
run("pcl_chain" ${build}/pcl_chain)
message(STATUS "pcl_chain:\n${out}")
if(NOT out MATCHES "removed_m3 ([0-9.]+)")
  message(FATAL_ERROR "pcl_chain printed no removed volume")
endif()
set(removed ${CMAKE_MATCH_1})
# The generated box is 48 m^3; the chain thins both dates to 0.2 m first: within 3 %.
if(removed LESS 46.56 OR removed GREATER 49.44)
  message(FATAL_ERROR "pcl_chain: removed ${removed} m^3, the box is 48 m^3 (3 % allowed)")
endif()
if(NOT err STREQUAL "")
  message(FATAL_ERROR "pcl_chain wrote to stderr:\n${err}")
endif()
message(STATUS "installed package: examples built and run; pcl_chain removed ${removed} m^3 of 48")
