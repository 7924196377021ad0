#pragma once
// Wakes the frame loop when a background worker has something to show. Between frames that draw
// nothing, the loop waits for a display frame's time (about 17 ms); without a wake-up, a result
// that arrives just after the wait began is shown a frame later than it could be. The window
// hooks glfwPostEmptyEvent here; the offscreen driver waits on the FrameWake itself.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

namespace merge::gui {

class FrameWake {
 public:
  /// Ends every wait_until until the next clear() at once, and calls the hook, if any. Any
  /// thread.
  void wake();
  /// Waits until `deadline`, or less if wake() was called since the last clear(). Returns true
  /// if it was woken.
  bool wait_until(std::chrono::steady_clock::time_point deadline);
  /// Called by the frame loop before a frame takes the workers' results: a wake-up from then on
  /// is for the next frame.
  void clear();
  /// `hook` is called by every wake() from then on (the window's glfwPostEmptyEvent); an empty
  /// function stops it. When this returns, no call of the previous hook is still running.
  void set_hook(std::function<void()> hook);

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool woken_ = false;
  std::function<void()> hook_;
};

}  // namespace merge::gui
