# volchange align against PCL's plain ICP and GICP from the same start, on the generated demolition pair;
# with --repetitive, on generated repetitive sites (bay grids, car rows, repeated windows).
if(TARGET volchange_registration AND TARGET volchange_scene)
  # --repetitive: the generated repetitive sites the tests use (issue 18), from their one source.
  set(sites ${PROJECT_SOURCE_DIR}/tests/registration_clouds)
  add_executable(bench_alignment bench_alignment.cpp repetitive_sites.cpp ${sites}/repetitive_site.cpp
                                 ${sites}/synthetic_site.cpp)
  target_include_directories(bench_alignment PRIVATE ${sites})
  target_link_libraries(bench_alignment PRIVATE volchange::registration volchange::scene volchange_pcl)
  volchange_warnings(bench_alignment)
  add_executable(bench_alignment_determinacy bench_alignment_determinacy.cpp)
  target_link_libraries(bench_alignment_determinacy PRIVATE volchange::registration volchange::filters volchange::scene)
  volchange_warnings(bench_alignment_determinacy)
endif()
