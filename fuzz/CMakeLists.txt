# libFuzzer targets (MERGE_STUDIO_FUZZ=ON, clang only): scripts/fuzz.sh configures build/fuzz with
#   CXX=clang++ -DMERGE_STUDIO_FUZZ=ON -DMERGE_STUDIO_BUILD_APP=OFF -DMERGE_STUDIO_BUILD_TESTS=OFF
# The libraries the target links are instrumented for coverage (fuzzer-no-link) and the
# sanitizers; the target itself links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MERGE_STUDIO_FUZZ needs clang++ (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}: "
                      "configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
endif()
set(MERGE_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
foreach(lib merge_dmdp merge_scenario merge_sim)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${MERGE_FUZZ_FLAGS})
endforeach()
add_executable(fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(fuzz_scenario PRIVATE merge_sim merge_warnings)
target_compile_options(fuzz_scenario PRIVATE -fsanitize=fuzzer ${MERGE_FUZZ_FLAGS})
target_link_options(fuzz_scenario PRIVATE -fsanitize=fuzzer,address,undefined)
set_target_properties(fuzz_scenario PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
