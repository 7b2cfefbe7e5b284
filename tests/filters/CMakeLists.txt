# The change detector on generated clouds with known change, and (once it exists) on the synthetic
# demolition scene. The volume stage has its own suite in tests/volume.
set(sources test_hierarchical_octree_comparator.cpp test_free_space_evidence.cpp test_density_change_detection.cpp
            test_changed_point_voxels.cpp test_real_pair.cpp test_line_of_sight.cpp test_false_positives.cpp
            test_moved_objects.cpp test_facade_surfaces.cpp test_ground_change.cpp test_sparse_walls.cpp
            test_sparse_low_buildings.cpp
            synthetic_site.cpp)
set(libs volchange::filters volchange_test_support)
if(TARGET volchange_scene)
  list(APPEND sources test_detection_on_scene.cpp test_detection_on_families.cpp test_swaying_crowns.cpp)
  list(APPEND libs volchange::scene)
endif()
volchange_add_test_suite(test_filters SOURCES ${sources} LIBS ${libs})
