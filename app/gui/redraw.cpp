#include "redraw.hpp"

#include <imgui.h>

#include <cstring>

#include "app_state.hpp"

namespace merge::gui {

namespace {

// 64-bit multiply-rotate hash of a byte range, folded into h.
std::uint64_t mix_bytes(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ull;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * kMul;
    h ^= h >> 29;
  }
  std::uint64_t tail = n;
  for (; i < n; ++i) tail = (tail << 8) | p[i];
  h = (h ^ tail) * kMul;
  return h ^ (h >> 32);
}

template <class T>
std::uint64_t mix_value(std::uint64_t h, const T& v) {
  return mix_bytes(h, &v, sizeof v);
}

}  // namespace

std::uint64_t draw_data_hash(const ImDrawData& d) {
  std::uint64_t h = mix_value(0x5BD1E995ull, d.DisplaySize);
  h = mix_value(h, d.DisplayPos);
  for (int n = 0; n < d.CmdListsCount; ++n) {
    const ImDrawList& list = *d.CmdLists[n];
    h = mix_bytes(h, list.VtxBuffer.Data, static_cast<std::size_t>(list.VtxBuffer.Size) * sizeof(ImDrawVert));
    h = mix_bytes(h, list.IdxBuffer.Data, static_cast<std::size_t>(list.IdxBuffer.Size) * sizeof(ImDrawIdx));
    for (const ImDrawCmd& c : list.CmdBuffer) {
      h = mix_value(h, c.ClipRect);
      h = mix_value(h, c.TextureId);
      h = mix_value(h, c.VtxOffset);
      h = mix_value(h, c.IdxOffset);
      h = mix_value(h, c.ElemCount);
      h = mix_value(h, c.UserCallback != nullptr);
    }
  }
  return h;
}

bool input_changed(RedrawGate& g, const ImGuiIO& io) {
  std::uint64_t s = mix_value(0, io.MousePos);
  s = mix_bytes(s, io.MouseDown, sizeof io.MouseDown);
  s = mix_bytes(s, io.KeysDown, sizeof io.KeysDown);
  s = mix_value(s, io.KeyCtrl);
  s = mix_value(s, io.KeyShift);
  s = mix_value(s, io.KeyAlt);
  const bool typed = io.InputQueueCharacters.Size > 0 || io.MouseWheel != 0 || io.MouseWheelH != 0;
  const bool changed = s != g.input_signature || typed;
  g.input_signature = s;
  return changed;
}

bool content_changed(RedrawGate& g, const AppState& app) {
  const bool preview = app.live_updates != g.seen_live && app.live && app.live->preview;
  g.seen_live = app.live_updates;
  const bool changed = app.generation != g.seen_generation || app.results_accepted != g.seen_results;
  g.seen_generation = app.generation;
  g.seen_results = app.results_accepted;
  return changed || preview || app.play.playing;
}

bool frame_is_captured(const AppState& app) { return app.figure_png.pending || app.exp.active; }

bool should_draw(RedrawGate& g, const ImDrawData& d, const FrameCause& cause, double now_s) {
  const std::uint64_t h = draw_data_hash(d);
  const bool same = g.drawn_once && h == g.drawn_hash;
  bool draw = g.every_frame || cause.must_draw || !g.drawn_once;
  if (!draw && !same) draw = cause.input || cause.new_content || now_s - g.drawn_at_s >= kBackgroundRedrawS;
  if (!draw) {
    ++g.frames_skipped;
    return false;
  }
  g.drawn_hash = h;
  g.drawn_once = true;
  g.drawn_at_s = now_s;
  ++g.frames_drawn;
  return true;
}

}  // namespace merge::gui
