# One GoogleTest executable a layer; a layer's tests are every tests/<layer>/*.cpp.
find_package(GTest REQUIRED)
include(GoogleTest)

function(merge_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main merge_warnings)
  target_compile_definitions(${name} PRIVATE
    MERGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MERGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Label: the suite's name without "test_" (ctest -L sumo).
  string(REGEX REPLACE "^test_" "" label ${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${label})
endfunction()

merge_add_test_suite(test_dmdp core merge_dmdp)
# test_internals.cpp tests internal pieces of the planner.
target_include_directories(test_dmdp PRIVATE ${PROJECT_SOURCE_DIR}/core/src/dmdp)
if(TARGET merge_sim)
  merge_add_test_suite(test_sim sim merge_sim)
  merge_add_test_suite(test_hardening hardening merge_sim)
endif()
if(TARGET merge_render)
  merge_add_test_suite(test_render render merge_render)
endif()
if(TARGET merge_gui)
  merge_add_test_suite(test_gui gui merge_gui)
endif()
# The SUMO layer: generation and the child process without SUMO; real co-simulations when it is
# built with SUMO (the tests that need it skip, saying so, otherwise).
merge_add_test_suite(test_sumo sumo merge_sumo)
if(TARGET merge-studio-sumo-worker)
  add_dependencies(test_sumo merge-studio-sumo-worker)
  target_compile_definitions(test_sumo PRIVATE MERGE_TEST_WITH_SUMO=1)
endif()
