# One GoogleTest executable a layer; a layer's tests are every tests/<layer>/*.cpp.
find_package(GTest REQUIRED)
include(GoogleTest)
# Test programs that render find the source tree's assets/ next to them, as merge-studio does.
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets ${CMAKE_CURRENT_BINARY_DIR}/assets SYMBOLIC)

function(merge_add_test_suite name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main merge_warnings)
  target_compile_definitions(${name} PRIVATE
    MERGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" MERGE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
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
  merge_add_test_suite(test_assets assets merge_render)
endif()
if(TARGET merge_gui)
  merge_add_test_suite(test_gui gui merge_gui)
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
