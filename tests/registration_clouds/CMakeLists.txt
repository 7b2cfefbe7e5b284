# Cloud alignment and accuracy reports (issue 5): generated sites with known change and known
# displacements, and the align / accuracy commands as a user runs them.
set(sources
  synthetic_site.cpp
  repetitive_site.cpp
  test_repetitive_site_alignment.cpp
  test_similarity_transform.cpp
  test_coarse_and_fine_alignment.cpp
  test_change_robust_alignment.cpp
  test_point_to_plane_accuracy.cpp
  test_align_accuracy_cli.cpp)
set(libs volchange::registration volchange_test_support nlohmann_json::nlohmann_json)
if(TARGET volchange_scene)
  list(APPEND sources test_demolition_series_alignment.cpp)
  list(APPEND libs volchange::scene)
endif()
volchange_add_test_suite(test_registration_clouds SOURCES ${sources} LIBS ${libs})
add_dependencies(test_registration_clouds volchange)
