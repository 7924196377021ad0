# examples/: short programs against the public API. Built with the project (MergeStudio:: are
# ALIAS targets there, and ctest runs each) or against an installed package:
# tests/install/consumer/CMakeLists.txt adds this folder after find_package(MergeStudio).
add_executable(example_01_one_plan 01_one_plan.cpp)
target_link_libraries(example_01_one_plan PRIVATE MergeStudio::dmdp)
add_executable(example_02_closed_loop 02_closed_loop.cpp)
target_link_libraries(example_02_closed_loop PRIVATE MergeStudio::sim)
add_executable(example_03_custom_predictor 03_custom_predictor.cpp)
target_link_libraries(example_03_custom_predictor PRIVATE MergeStudio::dmdp)

if(NOT TARGET merge_warnings)  # against an installed package: nothing more to do
  return()
endif()
foreach(example example_01_one_plan example_02_closed_loop example_03_custom_predictor)
  target_link_libraries(${example} PRIVATE merge_warnings)
endforeach()
if(NOT MERGE_STUDIO_BUILD_TESTS)
  return()
endif()
# ctest matches what each example prints (an example exits non-zero, printing no result line,
# when a plan is refused, infeasible or not clear of its zones): the results a reader is promised.
add_test(NAME Example.01_one_plan COMMAND example_01_one_plan)
set_tests_properties(Example.01_one_plan PROPERTIES
  PASS_REGULAR_EXPRESSION "feasible: V = [0-9.]+, first jerk [-+][0-9.]+ m/s\\^3")
add_test(NAME Example.02_closed_loop
         COMMAND example_02_closed_loop ${PROJECT_SOURCE_DIR}/scenarios/paper_scenario1.json)
set_tests_properties(Example.02_closed_loop PROPERTIES TIMEOUT 600
  PASS_REGULAR_EXPRESSION "dmdp +merged at .*entered a prohibited zone: no.*\nidm +merged at")
add_test(NAME Example.02_closed_loop_refuses_a_bad_file
         COMMAND example_02_closed_loop ${PROJECT_SOURCE_DIR}/tests/data/bad/dt_zero.json)
set_tests_properties(Example.02_closed_loop_refuses_a_bad_file PROPERTIES
  PASS_REGULAR_EXPRESSION "dt_zero.json: /planner/lattice/dt_s: dt_s = 0: must be finite and > 0")
add_test(NAME Example.03_custom_predictor COMMAND example_03_custom_predictor)
set_tests_properties(Example.03_custom_predictor PROPERTIES
  PASS_REGULAR_EXPRESSION "constant speed +first jerk.*\nbraking +first jerk")
