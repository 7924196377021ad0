// Defines ImGui's gl3w pointer table (IMGL3W_IMPL) once, for our build of the OpenGL3 backend.
// We only ever call imgl3wInit2(get_proc): imgl3wInit() would dlopen libGL and, in an OSMesa
// context, return dead pointers.
#include "render/gl_loader.hpp"

#include <algorithm>
#include <vector>

#define IMGL3W_IMPL
#include "imgui_impl_opengl3_loader.h"  // the patched copy (cmake/PatchImGuiLoader.cmake)

// load_procs stores one pointer per name into imgl3wProcs.ptr: the table must hold them all
// (Debian's unpatched 1.86 header declares one entry too few).
static_assert(sizeof(proc_names) / sizeof(proc_names[0]) ==
                  sizeof(imgl3wProcs.ptr) / sizeof(imgl3wProcs.ptr[0]),
              "the gl3w pointer table must hold every entry of proc_names");
static_assert(sizeof(imgl3wProcs.ptr) == sizeof(imgl3wProcs.gl),
              "the gl3w pointer table must cover every named entry point");

#ifndef GL_RENDERER
#define GL_RENDERER 0x1F01
#endif

namespace merge::render {

namespace {
GlProc gl_finish_proc = nullptr;  // glFinish: not in the ImGui backend's loader
}  // namespace

bool load_gl(GlGetProcAddress get) {
  if (get == nullptr) return false;
  // gl3w's own types: GL3WglProc is void(*)(void), the same as GlProc.
  if (imgl3wInit2(reinterpret_cast<GL3WGetProcAddressProc>(get)) != GL3W_OK) return false;
  gl_finish_proc = get("glFinish");
  return glClear != nullptr && glReadPixels != nullptr && glViewport != nullptr &&
         glClearColor != nullptr && glGetString != nullptr && gl_finish_proc != nullptr;
}

void gl_finish() { gl_finish_proc(); }

void gl_viewport(int x, int y, int w, int h) { glViewport(x, y, w, h); }

void gl_clear_color(float r, float g, float b, float a) {
  glClearColor(r, g, b, a);
  glClear(GL_COLOR_BUFFER_BIT);
}

void gl_read_rgba(int w, int h, unsigned char* out) {
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, out);
}

Image gl_read_image(int w, int h) {
  Image image;
  image.width = w;
  image.height = h;
  const std::size_t row = static_cast<std::size_t>(w) * 4;
  std::vector<unsigned char> gl(row * static_cast<std::size_t>(h));
  gl_read_rgba(w, h, gl.data());
  image.rgba.resize(gl.size());
  for (int y = 0; y < h; ++y)  // OpenGL's first row is the bottom one
    std::copy_n(gl.data() + static_cast<std::size_t>(h - 1 - y) * row, row,
                image.rgba.data() + static_cast<std::size_t>(y) * row);
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;  // opaque PNG
  return image;
}

const char* gl_version_string() {
  if (glGetString == nullptr) return "";
  const auto* s = glGetString(GL_VERSION);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

const char* gl_renderer_string() {
  if (glGetString == nullptr) return "";
  const auto* s = glGetString(GL_RENDERER);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

}  // namespace merge::render
