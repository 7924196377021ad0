#pragma once
// The OpenGL function loader of the app. Every GL call of merge-studio (the ImGui OpenGL3
// renderer and our own clear/viewport/read-back) goes through pointers obtained from the API
// that owns the current context: OSMesaGetProcAddress offscreen, glfwGetProcAddress in a window.
// Never link -lGL next to -lOSMesa: the gl* symbols would silently bind to one of them.
#include "render/image.hpp"

namespace merge::render {

using GlProc = void (*)();
using GlGetProcAddress = GlProc (*)(const char* name);

/// Loads the GL 3.x core functions used by the ImGui OpenGL3 backend and by this library from
/// `get`, for the context current on this thread. Returns false when a function is missing or the
/// context is older than GL 3.0.
bool load_gl(GlGetProcAddress get);

/// Thin wrappers over the loaded pointers (call load_gl first).
void gl_viewport(int x, int y, int w, int h);
void gl_clear_color(float r, float g, float b, float a);
/// Waits until every GL command issued so far has finished (its pixels are in the framebuffer).
void gl_finish();
/// Reads the RGBA8 pixels of the current framebuffer, bottom row first (OpenGL order).
void gl_read_rgba(int w, int h, unsigned char* out);
/// The current framebuffer's w x h pixels as an opaque image, top row first.
Image gl_read_image(int w, int h);
/// The GL_VERSION and GL_RENDERER strings of the current context ("" before load_gl).
const char* gl_version_string();
const char* gl_renderer_string();

}  // namespace merge::render
