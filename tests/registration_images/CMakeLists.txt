file(GLOB REGISTRATION_IMAGES_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
volchange_add_test_suite(test_registration_images
  SOURCES ${REGISTRATION_IMAGES_TESTS}
  LIBS volchange::registration volchange_test_support volchange_strecha_support ${OpenCV_LIBS} nlohmann_json::nlohmann_json
  ONE_PROCESS)  # the synthetic survey and its registration are rendered once for all the tests
