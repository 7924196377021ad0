# app/: the merge-studio program.
#   cli/     command-line commands (plan, simulate, compare, batch, render, bench): one file each
#   render/  plots on ImDrawList, the OSMesa offscreen context, PNG output (shared with the GUI)
#   gui/     the interactive Dear ImGui front end (GLFW window, or offscreen for tests)
#   main.cpp dispatches a command, or starts the GUI when there is none.
file(GLOB MERGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(merge-studio ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${MERGE_CLI_SOURCES})
target_include_directories(merge-studio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(merge-studio PRIVATE merge_sim merge_warnings)
set_target_properties(merge-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
