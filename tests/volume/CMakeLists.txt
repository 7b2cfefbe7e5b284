# The volume stage on generated surfaces (no detector), its GeoTIFF/CSV outputs, and, once the synthetic
# demolition scene exists, on the scene's truth-labelled changes.
set(sources test_volume_from_changed_voxels.cpp test_two_surface_columns.cpp test_footprint_holes.cpp test_height_change_raster.cpp test_neighbour_searches.cpp test_wall_crossing.cpp test_coarse_leaf_volumes.cpp test_roof_holes.cpp test_facade_front_holes.cpp
            synthetic_site.cpp)
set(libs volchange::filters volchange_test_support GDAL::GDAL)
if(TARGET volchange_scene)
  list(APPEND sources test_volume_on_scene.cpp test_volume_interval.cpp)
  list(APPEND libs volchange::scene)
endif()
volchange_add_test_suite(test_volume SOURCES ${sources} LIBS ${libs})
# The volume step's neighbour searches are private to filters: tested directly against brute force.
target_include_directories(test_volume PRIVATE ${PROJECT_SOURCE_DIR}/filters/src)
