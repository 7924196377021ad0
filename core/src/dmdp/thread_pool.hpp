#pragma once
// A small persistent pool: parallel_for(n, fn) calls fn(item, worker) for item in [0, n), the
// calling thread taking part. Items are handed out dynamically; results must not depend on
// which worker ran an item (the sweep writes disjoint rows).
#include <atomic>
#include <condition_variable>
#include <cstddef>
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

  /// fn(begin, end, worker) over chunks of `chunk` items.
  void parallel_for(std::size_t n, std::size_t chunk,
                    const std::function<void(std::size_t, std::size_t, int)>& fn);

 private:
  void worker_loop(int id);
  void run_chunks(int worker);
  void stop_all();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::size_t generation_ = 0;
  int busy_ = 0;
  bool stopping_ = false;
  const std::function<void(std::size_t, std::size_t, int)>* job_ = nullptr;
  std::size_t n_ = 0, chunk_ = 1;
  std::atomic<std::size_t> next_{0};
};

}  // namespace merge::dmdp::detail
