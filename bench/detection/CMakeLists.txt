# bench_detection: volchange's detector against PCL's octree change detector and cloud-to-cloud
# distances on the synthetic demolition series (accuracy), and `volchange detect` against PCL (speed).
if(TARGET volchange_scene AND TARGET volchange_filters)
  add_executable(bench_detection bench_detection.cpp)
  target_link_libraries(bench_detection PRIVATE volchange::filters volchange::scene volchange_pcl Boost::program_options)
  target_compile_definitions(bench_detection PRIVATE VOLCHANGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(bench_detection volchange)
  volchange_warnings(bench_detection)
endif()
