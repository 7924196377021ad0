#pragma once
// A small persistent pool: parallel_for(n, chunk, fn) calls fn(begin, end, worker) over chunks of
// [0, n), the calling thread taking part. Items are handed out dynamically; results must not
// depend on which worker ran an item (the passes write disjoint rows).
//
// A plan runs one parallel_for per time layer, a fraction of a millisecond each, so waking a
// sleeping thread (tens of microseconds) would cost as much as the work: workers spin briefly on
// an atomic generation counter before they block, and the caller spins until the layer is done.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace merge::dmdp::detail {

class ThreadPool {
 public:
  ThreadPool() = default;
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// Total threads including the caller; starts or stops workers as needed.
  void resize(int threads);
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// fn(begin, end, worker) over chunks of `chunk` items; returns when all are done.
  /// two_ended: the caller (worker 0) takes chunks from the front and worker 1 from the back
  /// (further workers from the front), so that with two threads each works through one
  /// contiguous end of [0, n) and they meet where their speeds put them: neighbouring items
  /// stay on one thread, and a thread slowed by its host takes fewer of them.
  void parallel_for(std::size_t n, std::size_t chunk,
                    const std::function<void(std::size_t, std::size_t, int)>& fn,
                    bool two_ended = false);

 private:
  void worker_loop(int id, std::uint64_t seen);
  void run_chunks(int worker);
  void stop_all();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};  // one increment per parallel_for
  std::atomic<int> busy_{0};                  // workers still in the current job
  std::atomic<bool> stopping_{false};
  const std::function<void(std::size_t, std::size_t, int)>* job_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1;
  bool two_ended_ = false;
  std::atomic<std::size_t> next_{0};
  // two-ended: the unclaimed chunks [front, back) as (front << 32) | back
  std::atomic<std::uint64_t> ends_{0};
};

}  // namespace merge::dmdp::detail
