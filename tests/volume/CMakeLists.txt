# The volume stage on generated surfaces (no detector), its GeoTIFF/CSV outputs, and, once the synthetic
# demolition scene exists, on the scene's truth-labelled changes.
set(sources test_volume_from_changed_voxels.cpp test_height_change_raster.cpp synthetic_site.cpp)
set(libs volchange::filters volchange_test_support GDAL::GDAL)
if(TARGET volchange_scene)
  list(APPEND sources test_volume_on_scene.cpp)
  list(APPEND libs volchange::scene)
endif()
volchange_add_test_suite(test_volume SOURCES ${sources} LIBS ${libs})
