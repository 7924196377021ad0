#include "frame_wake.hpp"

#include <utility>

namespace merge::gui {

void FrameWake::wake() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    woken_ = true;
    if (hook_) hook_();  // under the lock: set_hook waits for it
  }
  cv_.notify_all();
}

bool FrameWake::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mu_);
  return cv_.wait_until(lock, deadline, [this] { return woken_; });
}

void FrameWake::clear() {
  std::lock_guard<std::mutex> lock(mu_);
  woken_ = false;
}

void FrameWake::set_hook(std::function<void()> hook) {
  std::lock_guard<std::mutex> lock(mu_);
  hook_ = std::move(hook);
}

}  // namespace merge::gui
