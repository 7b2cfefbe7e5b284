# Strecha's real image sets for the tests and the benches (tests/registration_images, bench/registration,
# the dense checks): true cameras, two-date splits, an object rendered into chosen images.
add_library(volchange_strecha_support STATIC strecha_set.cpp)
target_include_directories(volchange_strecha_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(volchange_strecha_support PUBLIC volchange::registration ${OpenCV_LIBS})
volchange_warnings(volchange_strecha_support)
