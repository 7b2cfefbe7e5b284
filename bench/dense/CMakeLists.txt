# Dense reconstruction against known geometry (rendered scenes) and timed on the Strecha sets of ../shared.
add_executable(bench_densify bench_densify.cpp)
target_link_libraries(bench_densify PRIVATE volchange::dense volchange::registration ${OpenCV_LIBS})
volchange_warnings(bench_densify)
