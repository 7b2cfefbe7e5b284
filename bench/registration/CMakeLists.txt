# Image registration against ground truth and Debian's COLMAP, on the Strecha sets of ../shared.
add_executable(bench_registration_strecha bench_registration_strecha.cpp)
target_link_libraries(bench_registration_strecha PRIVATE volchange::registration volchange_strecha_support)
volchange_warnings(bench_registration_strecha)
add_executable(bench_registration_strategies bench_registration_strategies.cpp)
target_link_libraries(bench_registration_strategies PRIVATE volchange::registration ${OpenCV_LIBS})  # the renderer returns cv::Mat
volchange_warnings(bench_registration_strategies)
add_executable(bench_registration_large bench_registration_large.cpp)
target_link_libraries(bench_registration_large PRIVATE volchange::registration ${OpenCV_LIBS})
volchange_warnings(bench_registration_large)
