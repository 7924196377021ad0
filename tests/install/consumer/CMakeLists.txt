# A project outside this build that uses an installed Merge Studio the way a library user does:
# find_package(MergeStudio) and the MergeStudio:: targets, nothing else. It builds examples/
# (tests/install/build_against_package.sh passes MERGE_EXAMPLES_DIR and CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.22)
project(MergeStudioConsumer LANGUAGES CXX)
find_package(MergeStudio 0.1 REQUIRED)
if(NOT MERGE_EXAMPLES_DIR)
  message(FATAL_ERROR "set MERGE_EXAMPLES_DIR to the examples/ folder")
endif()
add_subdirectory(${MERGE_EXAMPLES_DIR} examples)
