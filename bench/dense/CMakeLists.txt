# Dense reconstruction against known geometry (rendered scenes) and timed on the Strecha sets of ../shared.
add_executable(bench_densify bench_densify.cpp)
target_link_libraries(bench_densify PRIVATE volchange::dense volchange::registration volchange_strecha_support ${OpenCV_LIBS})
volchange_warnings(bench_densify)
# bench_densify_strecha: the Strecha checks with true cameras (halves agreement, a painted wall's plane and
# coverage, the wall as change); bench_run_survey: `volchange run` from rendered images to volumes.
add_executable(bench_densify_strecha bench_densify_strecha.cpp)
target_link_libraries(bench_densify_strecha PRIVATE volchange_dense_checks)
volchange_warnings(bench_densify_strecha)
add_executable(bench_run_survey bench_run_survey.cpp)
target_link_libraries(bench_run_survey PRIVATE volchange_dense_checks nlohmann_json::nlohmann_json)
add_dependencies(bench_run_survey volchange)
volchange_warnings(bench_run_survey)
