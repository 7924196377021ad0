# Google Benchmark: the planner (bench_planner; the closed-loop table is `merge-studio bench`) and
# the closed loop in SUMO against the internal simulator (bench_sumo_loop).
find_package(benchmark REQUIRED)
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE merge_dmdp benchmark::benchmark merge_warnings)
set_target_properties(bench_planner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The closed loop with SUMO as the world against the internal simulator (docs/performance.md).
add_executable(bench_sumo_loop bench_sumo_loop.cpp)
target_link_libraries(bench_sumo_loop PRIVATE merge_study benchmark::benchmark merge_warnings)
target_compile_definitions(bench_sumo_loop PRIVATE MERGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_sumo_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(TARGET merge-studio-sumo-worker)
  add_dependencies(bench_sumo_loop merge-studio-sumo-worker)
endif()
