# bench_detection: volchange's detector against PCL's octree change detector and cloud-to-cloud
# distances on the synthetic demolition series (accuracy), and `volchange detect` against PCL (speed).
if(TARGET volchange_scene AND TARGET volchange_filters)
  add_executable(bench_detection bench_detection.cpp)
  target_link_libraries(bench_detection PRIVATE volchange::filters volchange::scene volchange_pcl Boost::program_options)
  target_compile_definitions(bench_detection PRIVATE VOLCHANGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(bench_detection volchange)
  volchange_warnings(bench_detection)
endif()

# detection_breakdown: per-class false positives / negatives of the detector on a chosen scene.
if(TARGET volchange_scene AND TARGET volchange_filters)
  add_executable(detection_breakdown detection_breakdown.cpp)
  target_link_libraries(detection_breakdown PRIVATE volchange::filters volchange::scene Boost::program_options)
  volchange_warnings(detection_breakdown)
endif()
