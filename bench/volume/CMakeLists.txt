# volume_calibration: are the volumes' 95% intervals calibrated? The analytic volumes of generated series
# against the intervals `volchange detect` reports (comparePair), interval by interval, and the no-change
# controls.
if(TARGET volchange_scene AND TARGET volchange_filters)
  add_executable(volume_calibration volume_calibration.cpp)
  target_link_libraries(volume_calibration PRIVATE volchange::filters volchange::scene Boost::program_options)
  if(EXISTS ${PROJECT_SOURCE_DIR}/sample_data/scene/include/volchange/scene/family_scene.h)
    target_compile_definitions(volume_calibration PRIVATE VOLCHANGE_HAVE_FAMILIES=1)
  endif()
  volchange_warnings(volume_calibration)
endif()
