# One GoogleTest executable a layer; a layer's tests are every tests/<layer>/*_test.cpp, the tree
# mirroring the code's (tests/dmdp for core/src/dmdp, tests/cli for app/cli, ...).
find_package(GTest REQUIRED)
include(GoogleTest)
# Test programs that render find the source tree's assets/ next to them, as merge-studio does.
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/assets SYMBOLIC)

# merge_add_test_suite(NAME DIR [LABEL label] [TIMEOUT s] [COST c] [ONE_PROCESS] [OPTIMISED]
#                      [FILES pattern] [EXCLUDE regex] LIBS libs...)
# COST: ctest -j starts costlier tests first. ctest learns the tests' times after a run, but a
# clean build has none: a suite of minutes long given a cost starts at once instead of ending last.
# ONE_PROCESS: one ctest test runs the whole program, so its tests share a costly fixture.
# OPTIMISED: the suite's own sources keep the build type's optimisation. Without it they compile
# at -O1 in a Release build (a third less compile time): the code under test is the libraries',
# which keep theirs; a suite whose own code does heavy work (a brute-force reference) says so.
# FILES: the sources of DIR matching the pattern (default *.cpp); EXCLUDE: leaves those out.
function(merge_add_test_suite name dir)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "ONE_PROCESS;OPTIMISED" "LABEL;TIMEOUT;COST;FILES;EXCLUDE"
                        "LIBS")
  if(NOT ARG_FILES)
    set(ARG_FILES "*.cpp")
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${ARG_FILES})
  if(ARG_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "${ARG_EXCLUDE}")
  endif()
  if(NOT sources)
    return()
  endif()
  if(NOT ARG_LABEL)  # default: the suite's name without "test_" (ctest -L sumo)
    string(REGEX REPLACE "^test_" "" ARG_LABEL ${name})
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${sources})
  if(NOT ARG_OPTIMISED)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main merge_warnings)
  target_compile_definitions(${name} PRIVATE
    MERGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MERGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABEL}
                         COST ${ARG_COST} SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_LABEL} COST ${ARG_COST})
  endif()
endfunction()

merge_add_test_suite(test_dmdp dmdp OPTIMISED LIBS merge_dmdp)
# internals_test.cpp tests internal pieces of the planner.
target_include_directories(test_dmdp PRIVATE ${PROJECT_SOURCE_DIR}/core/src/dmdp)
merge_add_test_suite(test_scenario scenario LIBS merge_scenario)
if(TARGET merge_sim)
  merge_add_test_suite(test_sim sim LIBS merge_sim merge_study)
  # problem_cache_test.cpp tests an internal piece of the simulator.
  target_include_directories(test_sim PRIVATE ${PROJECT_SOURCE_DIR}/core/src/sim)
  merge_add_test_suite(test_hardening hardening LIBS merge_sim)
endif()
if(TARGET merge_study)
  # The closed-loop safety campaigns (minutes): `ctest -L safety` runs them alone.
  merge_add_test_suite(test_safety safety LABEL safety TIMEOUT 1800 COST 100 LIBS merge_study)
endif()
if(TARGET merge_render)
  merge_add_test_suite(test_render render LIBS merge_render)
  merge_add_test_suite(test_assets assets LIBS merge_render)
endif()
if(TARGET merge_analysis)
  merge_add_test_suite(test_analysis analysis LIBS merge_analysis)
endif()
if(TARGET merge_gui)
  merge_add_test_suite(test_gui gui EXCLUDE "traffic_panel_test\\.cpp$" LIBS merge_gui)
  # The Traffic panel's scripted test runs SUMO: its own program, labelled sumo (it skips,
  # saying so, when built without SUMO).
  merge_add_test_suite(test_gui_traffic gui FILES traffic_panel_test.cpp LABEL sumo
                       LIBS merge_gui)
  if(TARGET merge-studio-sumo-worker)
    add_dependencies(test_gui_traffic merge-studio-sumo-worker)
    target_compile_definitions(test_gui_traffic PRIVATE MERGE_TEST_WITH_SUMO=1)
  endif()
endif()
if(TARGET merge-studio)
  # The command line, run as a user runs it: the merge-studio program in the build tree.
  merge_add_test_suite(test_cli cli LIBS merge_sim)
  add_dependencies(test_cli merge-studio)
  # batch_shard_test.cpp tests the batch's sharding unit (slices, sweep identity, merge) itself.
  target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/app/cli/batch_shards.cpp)
  target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/app)
  # Sharded sweeps on a real single-host Slurm cluster that the test starts (`ctest -L
  # cluster`); skipped, saying why, where Slurm cannot start. One process: one cluster and one
  # local batch for all its tests.
  merge_add_test_suite(test_cluster cluster TIMEOUT 300 ONE_PROCESS LIBS merge_scenario)
  add_dependencies(test_cluster merge-studio)
endif()
# The SUMO layer: generation and the child process without SUMO; real co-simulations when it is
# built with SUMO (the tests that need it skip, saying so, otherwise).
merge_add_test_suite(test_sumo sumo LIBS merge_study)
if(TARGET merge-studio-sumo-worker)
  add_dependencies(test_sumo merge-studio-sumo-worker)
  target_compile_definitions(test_sumo PRIVATE MERGE_TEST_WITH_SUMO=1)
endif()

# Install and package: the installed program with its assets and scenarios, and the examples
# built against the installed CMake package (tests/install/*.sh).
if(TARGET merge-studio)
  add_test(NAME Install.InstalledProgramRendersAndOpensTheGui
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/installed_program.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
  get_directory_property(merge_compile_options COMPILE_OPTIONS)
  string(REPLACE ";" " " merge_consumer_flags "${merge_compile_options}")
  add_test(NAME Install.ExamplesBuildAgainstTheInstalledPackage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/build_against_package.sh
                   ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER}
                   "${merge_consumer_flags}")
  set_tests_properties(Install.InstalledProgramRendersAndOpensTheGui
                       Install.ExamplesBuildAgainstTheInstalledPackage PROPERTIES TIMEOUT 900)
endif()
if(TARGET merge-studio AND TARGET merge-studio-sumo-worker)
  # The installed program runs SUMO with its installed worker, no environment variable set.
  add_test(NAME Install.InstalledProgramRunsSumoWithItsInstalledWorker
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/installed_sumo_worker.sh
                   ${PROJECT_BINARY_DIR})
  set_tests_properties(Install.InstalledProgramRunsSumoWithItsInstalledWorker
                       PROPERTIES TIMEOUT 300 LABELS sumo)
endif()


# The README's library snippet is examples/01_one_plan.cpp verbatim; the second test runs the
# check on a copy with one character changed, which it must refuse.
add_test(NAME Docs.ReadmeSnippetsAreTheCompiledExamples
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_snippets.cmake)
file(READ ${PROJECT_SOURCE_DIR}/README.md merge_readme)
string(REPLACE "params.threads = 2;" "params.threads = 3;" merge_readme "${merge_readme}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/README.drifted.md "${merge_readme}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md)
add_test(NAME Docs.ReadmeSnippetCheckRefusesADriftedCopy
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DREADME=${CMAKE_CURRENT_BINARY_DIR}/README.drifted.md
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_snippets.cmake)
set_tests_properties(Docs.ReadmeSnippetCheckRefusesADriftedCopy PROPERTIES
  PASS_REGULAR_EXPRESSION "-- differs: examples/01_one_plan.cpp")
