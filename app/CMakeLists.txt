# app/: the merge-studio program (docs/architecture.md). Each folder a layer, lower ones first:
#   assets/   finding the run-time files of the top-level assets/ folder, the text fonts
#   render/   draws plain figure data on ImDrawList; the OSMesa offscreen context, PNG output
#   analysis/ runs the planners of a scenario and builds the figure data render draws
#   cli/      command-line commands (plan, simulate, compare, batch, render, bench): one file each
#   gui/      the interactive Dear ImGui front end (GLFW window, or offscreen for tests)
#   main.cpp  dispatches to cli or gui, which are peers and never include each other.

# ---- Dear ImGui (Debian's libimgui-dev 1.86) and OSMesa -----------------------------------------
# libimgui.a holds the ImGui core and prebuilt backends. Its OpenGL3 backend finds GL by dlopening
# libGL, which gives dead pointers in an OSMesa context; so merge_render compiles the backend from
# Debian's source with IMGUI_IMPL_OPENGL_LOADER_CUSTOM and fills ImGui's gl3w pointer table from
# the API that owns the context (OSMesaGetProcAddress here, glfwGetProcAddress in the GUI), see
# render/gl_loader.hpp. Our objects define ImGui_ImplOpenGL3_* and imgl3w*, so the linker never
# pulls libimgui.a's own imgui_impl_opengl3.o. Never link -lGL together with -lOSMesa.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MERGE_OSMESA REQUIRED osmesa)
find_library(MERGE_IMGUI_LIBRARY NAMES libimgui.a imgui REQUIRED)
find_path(MERGE_IMGUI_INCLUDE_DIR imgui.h PATHS /usr/include/imgui REQUIRED)
find_library(MERGE_STB_LIBRARY NAMES stb REQUIRED)  # libimgui.a's font code uses stb_truetype
find_path(MERGE_STB_INCLUDE_DIR stb_image_write.h PATHS /usr/include/stb REQUIRED)
set(MERGE_IMGUI_BACKEND_SOURCE_DIR /usr/share/doc/libimgui-dev/examples/backends
    CACHE PATH "Folder of Dear ImGui's backend sources (imgui_impl_opengl3.cpp)")
if(NOT EXISTS ${MERGE_IMGUI_BACKEND_SOURCE_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "imgui_impl_opengl3.cpp not found in ${MERGE_IMGUI_BACKEND_SOURCE_DIR} "
                      "(install libimgui-dev or set MERGE_IMGUI_BACKEND_SOURCE_DIR)")
endif()

# ---- merge_assets: the assets folder (build or installed tree) and the text fonts ---------------
# Fonts are found through fontconfig from the patterns of assets/fonts.json.
pkg_check_modules(MERGE_FONTCONFIG REQUIRED fontconfig)
add_library(merge_assets STATIC ${CMAKE_CURRENT_SOURCE_DIR}/assets/asset_dir.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/assets/fonts.cpp)
target_include_directories(merge_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(merge_assets SYSTEM PUBLIC ${MERGE_IMGUI_INCLUDE_DIR}
                                           PRIVATE ${MERGE_FONTCONFIG_INCLUDE_DIRS})
target_link_libraries(merge_assets PUBLIC ${MERGE_IMGUI_LIBRARY} ${MERGE_STB_LIBRARY}
                                   PRIVATE ${MERGE_FONTCONFIG_LINK_LIBRARIES}
                                           nlohmann_json::nlohmann_json merge_warnings)
# The build tree's programs find the source tree's assets/ through a link next to them
# (assets/asset_dir.hpp); an installed program finds <prefix>/share/merge-studio/assets.
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/assets ${PROJECT_BINARY_DIR}/assets SYMBOLIC)

# ---- merge_render: the plots, the offscreen context, PNG files, the report ---------------------
file(GLOB MERGE_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
set(MERGE_IMGUI_OPENGL3_SOURCE ${MERGE_IMGUI_BACKEND_SOURCE_DIR}/imgui_impl_opengl3.cpp)
add_library(merge_render STATIC ${MERGE_RENDER_SOURCES} ${MERGE_IMGUI_OPENGL3_SOURCE})
set_source_files_properties(${MERGE_IMGUI_OPENGL3_SOURCE} PROPERTIES
  COMPILE_DEFINITIONS IMGUI_IMPL_OPENGL_LOADER_CUSTOM
  COMPILE_OPTIONS "-include;${CMAKE_CURRENT_SOURCE_DIR}/render/gl_backend_prefix.h;-w")
target_include_directories(merge_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                               ${PROJECT_SOURCE_DIR}/core/include)
# A unity build (scripts/test.sh) keeps the OSMesa context out of the batches: GL/osmesa.h does
# not compile after the GL loader's declarations.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/render/osmesa_context.cpp PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON)
# The backend and gl_loader.cpp include the loader header from a patched copy in the build tree
# (cmake/PatchImGuiLoader.cmake), found before Debian's own.
include(${PROJECT_SOURCE_DIR}/cmake/PatchImGuiLoader.cmake)
set(MERGE_IMGUI_LOADER_DIR ${CMAKE_CURRENT_BINARY_DIR}/imgui_loader)
file(MAKE_DIRECTORY ${MERGE_IMGUI_LOADER_DIR})
merge_patch_imgui_loader(${MERGE_IMGUI_INCLUDE_DIR}/backends/imgui_impl_opengl3_loader.h
                         ${MERGE_IMGUI_LOADER_DIR})
target_include_directories(merge_render SYSTEM BEFORE PRIVATE ${MERGE_IMGUI_LOADER_DIR})
target_include_directories(merge_render SYSTEM PUBLIC ${MERGE_IMGUI_INCLUDE_DIR}
  ${MERGE_IMGUI_INCLUDE_DIR}/backends ${MERGE_STB_INCLUDE_DIR} ${MERGE_OSMESA_INCLUDE_DIRS})
target_link_libraries(merge_render PUBLIC merge_assets ${MERGE_IMGUI_LIBRARY} ${MERGE_STB_LIBRARY}
                                          ${MERGE_OSMESA_LINK_LIBRARIES}
                                          ${CMAKE_DL_LIBS} Threads::Threads
                                   PRIVATE nlohmann_json::nlohmann_json merge_warnings)

# ---- merge_analysis: closed-loop runs -> figure data (the only app layer that runs planners) ----
if(NOT TARGET merge_study)
  return()  # the program needs the simulator
endif()
add_library(merge_analysis STATIC ${CMAKE_CURRENT_SOURCE_DIR}/analysis/figure_data_builder.cpp)
target_include_directories(merge_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(merge_analysis PUBLIC merge_render merge_study PRIVATE merge_warnings)

# ---- merge_gui: the interactive front end (app/gui/CMakeLists.txt) -------------------------------
add_subdirectory(gui)

# ---- merge-studio: main.cpp, the cli commands (compiled into the program: each registers itself
# with a static object) and the GUI library ----------------------------------------------------
file(GLOB MERGE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(merge-studio ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp ${MERGE_CLI_SOURCES})
# Each command file names its help text and registration alike: a unity build leaves them apart.
set(MERGE_CLI_COMMAND_SOURCES ${MERGE_CLI_SOURCES})
list(FILTER MERGE_CLI_COMMAND_SOURCES INCLUDE REGEX "/cmd_[^/]*\\.cpp$")
set_source_files_properties(${MERGE_CLI_COMMAND_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(merge-studio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(merge-studio PRIVATE merge_analysis merge_gui merge_warnings)
target_compile_definitions(merge-studio PRIVATE MERGE_STUDIO_VERSION="${PROJECT_VERSION}")
set_target_properties(merge-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
