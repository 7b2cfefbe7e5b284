# volchange's plugin ABI (include/volchange/plugins/plugin_abi.h), the host that loads plugins and the SDK
# plugins are written with (library volchange_plugins), the plugins wrapping the library, and qVolChange,
# the CloudCompare plugin (cloudcompare/).
# Cache variables, so that volchange_add_plugin and the tests see them from any folder.
set(VOLCHANGE_PLUGIN_SUBDIR lib/volchange/plugins CACHE INTERNAL "plugins below the install prefix")
set(VOLCHANGE_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${VOLCHANGE_PLUGIN_SUBDIR} CACHE INTERNAL "plugins in the build tree")

volchange_add_library(plugins
  SOURCES src/cloud_exchange.cpp src/param_value.cpp src/plugin.cpp src/plugin_sdk.cpp src/plugin_search.cpp
  PUBLIC_DEPS volchange::common
  PRIVATE_DEPS ${CMAKE_DL_LIBS})
set_source_files_properties(src/plugin_search.cpp PROPERTIES COMPILE_DEFINITIONS
  "VOLCHANGE_PLUGIN_SUBDIR=\"${VOLCHANGE_PLUGIN_SUBDIR}\";VOLCHANGE_PLUGIN_INSTALL_DIR=\"${CMAKE_INSTALL_PREFIX}/${VOLCHANGE_PLUGIN_SUBDIR}\"")

# volchange_add_plugin(NAME SOURCES ... [LIBS ...] [OUTPUT_DIRECTORY dir]): the module volchange_NAME.so.
# Only the entry point is exported: the static volchange and PCL code inside stays private to the plugin,
# so two plugins (or a host with its own PCL) never bind to each other's copies.
function(volchange_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBS" ${ARGN})
  add_library(volchange_plugin_${name} MODULE ${ARG_SOURCES})
  if(NOT ARG_OUTPUT_DIRECTORY)
    set(ARG_OUTPUT_DIRECTORY ${VOLCHANGE_PLUGIN_BUILD_DIR})
    install(TARGETS volchange_plugin_${name} LIBRARY DESTINATION ${VOLCHANGE_PLUGIN_SUBDIR})
  endif()
  target_link_libraries(volchange_plugin_${name} PRIVATE volchange::plugins ${ARG_LIBS})
  target_link_options(volchange_plugin_${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  set_target_properties(volchange_plugin_${name} PROPERTIES
    PREFIX "" OUTPUT_NAME volchange_${name} LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  volchange_warnings(volchange_plugin_${name})
endfunction()

# The plugins wrapping the library, built as its components land.
if(TARGET volchange_filters)
  volchange_add_plugin(detect SOURCES change/detect_plugin.cpp LIBS volchange::filters)
  volchange_add_plugin(volume SOURCES volume/volume_plugin.cpp LIBS volchange::filters)
endif()
if(TARGET volchange_registration)
  volchange_add_plugin(registration SOURCES registration/registration_plugin.cpp LIBS volchange::registration)
endif()
foreach(p detect volume registration)
  if(TARGET volchange_plugin_${p})
    target_compile_definitions(volchange_plugin_${p} PRIVATE VOLCHANGE_VERSION="${PROJECT_VERSION}")
  endif()
endforeach()

add_subdirectory(cloudcompare)
