# volchange align against PCL's plain ICP and GICP from the same start, on the generated demolition pair.
if(TARGET volchange_registration AND TARGET volchange_scene)
  add_executable(bench_alignment bench_alignment.cpp)
  target_link_libraries(bench_alignment PRIVATE volchange::registration volchange::scene volchange_pcl)
  volchange_warnings(bench_alignment)
  add_executable(bench_alignment_determinacy bench_alignment_determinacy.cpp)
  target_link_libraries(bench_alignment_determinacy PRIVATE volchange::registration volchange::filters volchange::scene)
  volchange_warnings(bench_alignment_determinacy)
endif()
