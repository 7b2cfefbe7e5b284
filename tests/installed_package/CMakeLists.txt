# The installed package as a user's project meets it: install the build (component Development) into a
# temporary prefix, then configure, build and run examples/ against it in a C++-only project.
add_test(NAME installed_package
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DCOMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_package.cmake)
set_tests_properties(installed_package PROPERTIES TIMEOUT 900)
