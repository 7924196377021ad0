# Google Benchmark micro-benchmarks of the planner (the closed-loop table is `merge-studio bench`).
find_package(benchmark REQUIRED)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE merge_dmdp benchmark::benchmark merge_warnings)
set_target_properties(bench_planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
