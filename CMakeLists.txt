cmake_minimum_required(VERSION 3.22)
project(MergeStudio VERSION 0.1.0 LANGUAGES C CXX)

# ---- Build options -----------------------------------------------------------------------------
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MERGE_STUDIO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MERGE_STUDIO_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(MERGE_STUDIO_BUILD_APP "Build the merge-studio program (needs ImGui, GLFW, OSMesa)" ON)
option(MERGE_STUDIO_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MERGE_STUDIO_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(MERGE_STUDIO_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

add_library(merge_warnings INTERFACE)
target_compile_options(merge_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)

# Floating-point results must not depend on where the compiler fuses multiply-adds: the sweep,
# the plan extraction and the tests evaluate the same expressions and compare them exactly.
add_compile_options(-ffp-contract=off)
if(MERGE_STUDIO_NATIVE AND NOT MERGE_STUDIO_FUZZ)
  add_compile_options(-march=native)
endif()
if(MERGE_STUDIO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
include(GNUInstallDirs)

# ---- SUMO (optional): co-simulation with reactive traffic (docs/sumo.md) ------------------------
# Debian: libsumocpp in package sumo, its SUMOConfig.cmake in sumo-tools. AUTO builds with SUMO
# when it is found; ON requires it; OFF never uses it.
set(MERGE_STUDIO_WITH_SUMO AUTO CACHE STRING "Build the SUMO co-simulation: AUTO, ON or OFF")
set_property(CACHE MERGE_STUDIO_WITH_SUMO PROPERTY STRINGS AUTO ON OFF)
set(MERGE_SUMO_ENABLED OFF)
if(NOT MERGE_STUDIO_WITH_SUMO STREQUAL "OFF")
  find_package(SUMO CONFIG QUIET)
  if(SUMO_FOUND AND TARGET SUMO::libsumocpp)
    set(MERGE_SUMO_ENABLED ON)
    message(STATUS "SUMO: found (${SUMO_DIR}); building the SUMO worker and its tests")
  elseif(MERGE_STUDIO_WITH_SUMO STREQUAL "ON")
    message(FATAL_ERROR "MERGE_STUDIO_WITH_SUMO=ON but SUMO was not found: install the Debian "
                        "packages sumo and sumo-tools (scripts/setup.sh)")
  endif()
endif()
if(MERGE_STUDIO_WITH_SUMO STREQUAL "OFF")
  message(STATUS "SUMO: off (MERGE_STUDIO_WITH_SUMO=OFF); building without SUMO co-simulation, "
                 "its tests are skipped")
elseif(NOT MERGE_SUMO_ENABLED)
  message(STATUS "SUMO: not found; missing: SUMOConfig.cmake (Debian package sumo-tools) and "
                 "libsumocpp (package sumo), see scripts/setup.sh. Building without SUMO "
                 "co-simulation; its tests are skipped.")
endif()

add_subdirectory(core)
if(MERGE_STUDIO_BUILD_APP AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
if(MERGE_STUDIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MERGE_STUDIO_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(MERGE_STUDIO_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
# cmake --install, find_package(MergeStudio), cpack -G DEB; MergeStudio:: ALIAS targets.
if(NOT MERGE_STUDIO_FUZZ)
  include(cmake/MergeStudioInstall.cmake)
endif()
if(TARGET merge_sim AND NOT MERGE_STUDIO_FUZZ)
  add_subdirectory(examples)
endif()
