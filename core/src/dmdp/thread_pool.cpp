#include "thread_pool.hpp"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define MERGE_CPU_RELAX() _mm_pause()
#else
#define MERGE_CPU_RELAX() std::this_thread::yield()
#endif

namespace merge::dmdp::detail {
namespace {
// About 50 microseconds of spinning before a worker blocks on the condition variable.
constexpr int kSpinsBeforeSleep = 2000;
}  // namespace

ThreadPool::~ThreadPool() { stop_all(); }

void ThreadPool::stop_all() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  stopping_.store(false, std::memory_order_release);
}

void ThreadPool::resize(int threads) {
  const int wanted = std::max(threads, 1) - 1;
  if (wanted == static_cast<int>(workers_.size())) return;
  stop_all();
  // A new worker starts from the current generation, read here and not in the new thread, so
  // that a job published before the thread runs is not missed.
  const std::uint64_t start = generation_.load(std::memory_order_acquire);
  for (int i = 0; i < wanted; ++i)
    workers_.emplace_back([this, i, start] { worker_loop(i + 1, start); });
}

void ThreadPool::run_chunks(int worker) {
  if (two_ended_) {
    const bool from_back = worker == 1;
    std::uint64_t ends = ends_.load(std::memory_order_relaxed);
    for (;;) {
      const std::uint64_t front = ends >> 32, back = ends & 0xffffffffu;
      if (front >= back) return;
      const std::uint64_t chunk = from_back ? back - 1 : front;
      const std::uint64_t next = from_back ? (front << 32) | (back - 1) : ((front + 1) << 32) | back;
      if (!ends_.compare_exchange_weak(ends, next, std::memory_order_relaxed)) continue;
      const std::size_t begin = static_cast<std::size_t>(chunk) * chunk_;
      (*job_)(begin, std::min(n_, begin + chunk_), worker);
      ends = ends_.load(std::memory_order_relaxed);
    }
  }
  for (;;) {
    const std::size_t begin = next_.fetch_add(chunk_, std::memory_order_relaxed);
    if (begin >= n_) return;
    (*job_)(begin, std::min(n_, begin + chunk_), worker);
  }
}

void ThreadPool::worker_loop(int id, std::uint64_t seen) {
  for (;;) {
    int spins = 0;
    std::uint64_t g;
    while ((g = generation_.load(std::memory_order_acquire)) == seen) {
      if (stopping_.load(std::memory_order_acquire)) return;
      if (++spins < kSpinsBeforeSleep) {
        MERGE_CPU_RELAX();
        continue;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] {
        return generation_.load(std::memory_order_acquire) != seen ||
               stopping_.load(std::memory_order_acquire);
      });
      spins = 0;
    }
    seen = g;
    run_chunks(id);
    busy_.fetch_sub(1, std::memory_order_acq_rel);
  }
}

void ThreadPool::parallel_for(std::size_t n, std::size_t chunk,
                              const std::function<void(std::size_t, std::size_t, int)>& fn,
                              bool two_ended) {
  if (n == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  const std::size_t chunks = (n + chunk - 1) / chunk;
  if (workers_.empty() || chunks == 1) {
    for (std::size_t b = 0; b < n; b += chunk) fn(b, std::min(n, b + chunk), 0);
    return;
  }
  job_ = &fn;
  n_ = n;
  chunk_ = chunk;
  two_ended_ = two_ended && chunks < (std::size_t{1} << 32);
  next_.store(0, std::memory_order_relaxed);
  ends_.store(static_cast<std::uint64_t>(chunks), std::memory_order_relaxed);  // front 0, back chunks
  busy_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
  {
    // Under the lock, so that a worker about to block sees the new generation or is woken.
    std::lock_guard<std::mutex> lock(mutex_);
    generation_.fetch_add(1, std::memory_order_acq_rel);
  }
  wake_.notify_all();
  run_chunks(0);
  // Spin for the last chunks of the others; past that, yield the core (a worker that lost its
  // core to another process must get it back to finish).
  for (int spins = 0; busy_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < kSpinsBeforeSleep) {
      MERGE_CPU_RELAX();
    } else {
      std::this_thread::yield();
    }
  }
  job_ = nullptr;
}

}  // namespace merge::dmdp::detail
