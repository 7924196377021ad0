// When a frame must be rasterised. The UI is built every frame (it handles input and picks up
// the worker's results), but drawing it costs far more than building it where GL runs on the
// CPU (llvmpipe, OSMesa): a frame that looks like the last drawn one is not drawn again, and a
// frame that changed only by itself (a progress figure, a blinking cursor) is drawn at most
// kBackgroundRedrawS apart (the closed loops streaming in among them). Input, an edit, a first
// plan, a complete result and captures are drawn at once.
#pragma once

#include <cstdint>

struct ImDrawData;
struct ImGuiIO;

namespace merge::gui {

struct AppState;

/// [s] the shortest time between two frames drawn for changes nobody asked for.
constexpr double kBackgroundRedrawS = 0.2;

/// What happened in this frame besides its own drawing.
struct FrameCause {
  bool input = false;          // the user (or a script) moved, clicked, scrolled or typed
  bool new_content = false;    // an edit or a result of the worker arrived
  bool must_draw = false;      // the frame is captured (screenshot, export) or was damaged
};

/// The redraw decision's memory, one per window or offscreen context.
struct RedrawGate {
  bool every_frame = false;        // draw every frame (the behaviour without the gate)
  std::uint64_t drawn_hash = 0;    // of the last drawn frame's draw data
  bool drawn_once = false;
  double drawn_at_s = -1e9;        // [s] when it was drawn
  std::uint64_t input_signature = 0;
  std::uint64_t seen_generation = 0;
  int seen_results = 0, seen_live = 0;
  int frames_drawn = 0, frames_skipped = 0;
};

/// A hash of everything ImGui is about to draw (vertices, indices, commands, textures, clips).
std::uint64_t draw_data_hash(const ImDrawData& d);

/// Whether this frame's input differs from the last frame's (pointer, buttons, wheel, keys,
/// typed characters); remembers this frame's.
bool input_changed(RedrawGate& g, const ImGuiIO& io);

/// Whether an edit, a first plan or a complete result arrived since the last call, or the
/// playback moves (it is drawn at the frame rate). The closed loops streaming in between are
/// changes of the frame's own, drawn kBackgroundRedrawS apart.
bool content_changed(RedrawGate& g, const AppState& app);

/// Whether this frame is read back after drawing: a figure's PNG, a video frame.
bool frame_is_captured(const AppState& app);

/// Whether the frame whose draw data is `d` must be drawn at `now_s`; records it if so.
bool should_draw(RedrawGate& g, const ImDrawData& d, const FrameCause& cause, double now_s);

}  // namespace merge::gui
