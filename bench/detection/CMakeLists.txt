if(TARGET volchange_scene AND TARGET volchange_filters)
  # The anchors every detection benchmark measures against: PCL's octree change detector and C2C distance.
  add_library(volchange_bench_anchors STATIC anchors.cpp)
  target_link_libraries(volchange_bench_anchors PUBLIC volchange::filters volchange_pcl)
  volchange_warnings(volchange_bench_anchors)

  # bench_detection: volchange's detector against the anchors on the synthetic demolition series
  # (accuracy), and `volchange detect` against PCL (speed).
  add_executable(bench_detection bench_detection.cpp)
  target_link_libraries(bench_detection PRIVATE volchange_bench_anchors volchange::scene Boost::program_options)
  target_compile_definitions(bench_detection PRIVATE VOLCHANGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(bench_detection volchange)
  volchange_warnings(bench_detection)

  # detection_breakdown: per-class false positives / negatives of the detector on a chosen scene.
  add_executable(detection_breakdown detection_breakdown.cpp)
  target_link_libraries(detection_breakdown PRIVATE volchange::filters volchange::scene Boost::program_options)
  volchange_warnings(detection_breakdown)

  # bench_families: the detector on the scene families (yard, airborne LiDAR, earthworks, facade and
  # their no-change controls) against the same anchors, with an ablation of its point-level rules.
  add_executable(bench_families bench_families.cpp)
  target_link_libraries(bench_families PRIVATE volchange_bench_anchors volchange::scene Boost::program_options)
  volchange_warnings(bench_families)

  # false_positive_breakdown: the detector's false positives on a family's change pair and control, by
  # point class, own-date neighbours (in spacings) and the stage that would drop them.
  add_executable(false_positive_breakdown false_positive_breakdown.cpp)
  target_link_libraries(false_positive_breakdown PRIVATE volchange::filters volchange::scene Boost::program_options)
  volchange_warnings(false_positive_breakdown)
endif()
