# merge_gui: the interactive Dear ImGui front end (docs/gui.md). The UI (app_state, edit, worker,
# files, ui, panels, views, script) is platform-free; gui_window_glfw.cpp is the GLFW window and
# gui_offscreen.cpp the OSMesa driver used by tests and screenshots (it never calls GLFW).
pkg_check_modules(MERGE_GLFW REQUIRED glfw3)
file(GLOB MERGE_GUI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(merge_gui STATIC ${MERGE_GUI_SOURCES})
target_include_directories(merge_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(merge_gui SYSTEM PUBLIC ${MERGE_GLFW_INCLUDE_DIRS})
target_link_libraries(merge_gui PUBLIC merge_analysis ${MERGE_GLFW_LINK_LIBRARIES}
                                       Threads::Threads PRIVATE merge_warnings)
