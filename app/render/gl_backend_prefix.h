/* Force-included (-include) when compiling Debian's imgui_impl_opengl3.cpp with
 * IMGUI_IMPL_OPENGL_LOADER_CUSTOM: gives the backend the declarations of ImGui's gl3w loader
 * (the pointer table imgl3wProcs and the gl* macros). The table itself is defined, and filled
 * through a caller-given GetProcAddress, in gl_loader.cpp. */
#include "imgui_impl_opengl3_loader.h"
