#include "thread_pool.hpp"

#include <algorithm>

namespace merge::dmdp::detail {

ThreadPool::~ThreadPool() { stop_all(); }

void ThreadPool::stop_all() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
  workers_.clear();
  stopping_ = false;
}

void ThreadPool::resize(int threads) {
  const int wanted = std::max(threads, 1) - 1;
  if (wanted == static_cast<int>(workers_.size())) return;
  stop_all();
  for (int i = 0; i < wanted; ++i) workers_.emplace_back([this, i] { worker_loop(i + 1); });
}

void ThreadPool::run_chunks(int worker) {
  for (;;) {
    const std::size_t begin = next_.fetch_add(chunk_);
    if (begin >= n_) return;
    (*job_)(begin, std::min(n_, begin + chunk_), worker);
  }
}

void ThreadPool::worker_loop(int id) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    run_chunks(id);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }
}

void ThreadPool::parallel_for(std::size_t n, std::size_t chunk,
                              const std::function<void(std::size_t, std::size_t, int)>& fn) {
  if (n == 0) return;
  chunk = std::max<std::size_t>(chunk, 1);
  if (workers_.empty() || n <= chunk) {
    for (std::size_t b = 0; b < n; b += chunk) fn(b, std::min(n, b + chunk), 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = &fn;
    n_ = n;
    chunk_ = chunk;
    next_.store(0);
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  wake_.notify_all();
  run_chunks(0);
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
  job_ = nullptr;
}

}  // namespace merge::dmdp::detail
