// The redraw gate: a frame identical to the last drawn one is not drawn again, changes of the
// frame's own are drawn at most kBackgroundRedrawS apart, input, new content and captures at
// once; and what is on screen is what drawing every frame would show.
#include <gtest/gtest.h>
#include <imgui.h>

#include <filesystem>

#include "redraw.hpp"
#include "render/image.hpp"
#include "script_fixture.hpp"

namespace fs = std::filesystem;
using namespace merge;
using namespace merge_test;

namespace {

// Draw data with no lists: its size is all that tells two frames apart.
ImDrawData frame_of_size(float w) {
  ImDrawData d;
  d.Valid = true;
  d.DisplaySize = ImVec2(w, 100);
  return d;
}

}  // namespace

TEST(GuiRedraw, SameFramesAreNotDrawnAgainAndOwnChangesWait) {
  gui::RedrawGate g;
  const ImDrawData a = frame_of_size(100), b = frame_of_size(200), c = frame_of_size(300);
  const gui::FrameCause none, input{true, false, false}, content{false, true, false},
      capture{false, false, true};
  EXPECT_TRUE(gui::should_draw(g, a, none, 0.0));    // the first frame
  EXPECT_FALSE(gui::should_draw(g, a, none, 0.01));  // the same
  EXPECT_FALSE(gui::should_draw(g, a, input, 0.02)); // input that changed nothing drawn
  EXPECT_FALSE(gui::should_draw(g, a, content, 0.03));
  EXPECT_TRUE(gui::should_draw(g, a, capture, 0.04));  // read back: drawn whatever
  // A change of its own waits until kBackgroundRedrawS after the last drawn frame.
  EXPECT_FALSE(gui::should_draw(g, b, none, 0.04 + gui::kBackgroundRedrawS / 2));
  EXPECT_TRUE(gui::should_draw(g, b, none, 0.04 + gui::kBackgroundRedrawS));
  EXPECT_TRUE(gui::should_draw(g, c, input, 0.04 + gui::kBackgroundRedrawS + 0.001));
  EXPECT_TRUE(gui::should_draw(g, a, content, 0.04 + gui::kBackgroundRedrawS + 0.002));
  EXPECT_EQ(g.frames_drawn, 5);
  EXPECT_EQ(g.frames_skipped, 4);
  gui::RedrawGate every;
  every.every_frame = true;
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(gui::should_draw(every, a, none, i * 0.001));
}

TEST(GuiRedraw, InputChangesAreThePointerButtonsWheelKeysAndText) {
  ImGuiContext* ctx = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  gui::RedrawGate g;
  gui::input_changed(g, io);
  EXPECT_FALSE(gui::input_changed(g, io));  // nothing moved
  io.MousePos = ImVec2(10, 20);
  EXPECT_TRUE(gui::input_changed(g, io));
  EXPECT_FALSE(gui::input_changed(g, io));
  io.MouseDown[0] = true;
  EXPECT_TRUE(gui::input_changed(g, io));
  io.MouseWheel = 1;
  EXPECT_TRUE(gui::input_changed(g, io));  // a wheel step is input in every frame it is set
  io.MouseWheel = 0;
  gui::input_changed(g, io);
  io.KeysDown[65] = true;
  EXPECT_TRUE(gui::input_changed(g, io));
  io.AddInputCharacter('x');
  EXPECT_TRUE(gui::input_changed(g, io));
  ImGui::DestroyContext(ctx);
}

TEST(GuiRedraw, DrawnDataHashSeesEveryVertex) {
  ImGuiContext* ctx = ImGui::CreateContext();
  ImGui::GetIO().Fonts->Build();
  ImDrawList list(ImGui::GetDrawListSharedData());
  list._ResetForNewFrame();
  list.PushClipRectFullScreen();
  list.AddRectFilled(ImVec2(0, 0), ImVec2(10, 10), 0xff0000ff);
  ImDrawList* lists[] = {&list};
  ImDrawData d;
  d.Valid = true;
  d.CmdLists = lists;
  d.CmdListsCount = 1;
  d.DisplaySize = ImVec2(100, 100);
  const std::uint64_t h1 = gui::draw_data_hash(d);
  EXPECT_EQ(gui::draw_data_hash(d), h1);
  list.VtxBuffer[2].col = 0xff00ff00;  // one vertex's colour
  const std::uint64_t h2 = gui::draw_data_hash(d);
  EXPECT_NE(h2, h1);
  list.VtxBuffer[2].pos.x += 0.5f;  // one vertex's position
  EXPECT_NE(gui::draw_data_hash(d), h2);
  ImGui::DestroyContext(ctx);
}

// The offscreen UI waiting after its plans draws almost nothing (every frame without the gate),
// and what its buffer holds after the frames it did not draw is what drawing them gives.
TEST(GuiRedraw, AnIdleUiIsNotRedrawnAndItsBufferIsWhatDrawingGives) {
  const std::string dir = temp_dir("redraw");
  const std::string light = write_light(dir);
  const std::string shot = dir + "/drawn.png";
  int idle_drawn[2] = {0, 0}, idle_built[2] = {0, 0};
  render::Image kept;  // the buffer at the last idle frame of the gated run
  bool held_back = false;  // that frame differs from the last drawn one (the gate waits)
  for (int gated = 0; gated < 2; ++gated) {
    const std::string script = dir + "/t" + std::to_string(gated) + ".script";
    write_text(script, "open " + light + "\nwait_idle 300\nwait 5\nmark idle\nwait 40\nmark\n"
                       "screenshot " + shot + "\n");
    gui::GuiOptions o = script_options(script, dir + "/state");
    o.draw_every_frame = gated == 0;
    int drawn_at_mark = -1;
    const int rc = gui::run_offscreen(o, {}, [&](gui::AppState& app) {
      if (app.script_mark != "idle") return;
      if (drawn_at_mark < 0) drawn_at_mark = app.redraw.frames_drawn;
      ++idle_built[gated];
      idle_drawn[gated] = app.redraw.frames_drawn - drawn_at_mark;
      if (gated == 1) {
        kept = app.capture();
        held_back = gui::draw_data_hash(*ImGui::GetDrawData()) != app.redraw.drawn_hash;
      }
    });
    ASSERT_EQ(rc, 0);
  }
  EXPECT_GE(idle_built[0], 40);
  EXPECT_GE(idle_drawn[0], idle_built[0] - 1);  // every frame
  EXPECT_GE(idle_built[1], 40);
  EXPECT_LE(idle_drawn[1], 1);  // nothing changed while idle
  render::Image drawn;  // the frame after, drawn for the screenshot
  std::string err;
  ASSERT_TRUE(render::read_png(shot, &drawn, &err)) << err;
  ASSERT_EQ(kept.width, drawn.width);
  ASSERT_EQ(kept.height, drawn.height);
  const std::int64_t differing = render::compare_images(kept, drawn, 0).differing_pixels;
  // On a difference both images stay in the test's folder for a look.
  if (differing != 0) render::write_png(kept, dir + "/kept.png", &err);
  EXPECT_EQ(differing, 0) << "the kept buffer " << dir << "/kept.png differs from the frame "
                          << "drawn after it, " << shot << (held_back
                              ? "; the UI had changed and the gate was holding the change back"
                              : "; the last idle frame was the one drawn");
  if (differing == 0) fs::remove_all(dir);
}
