// Internal pieces of the planner (core/src/dmdp): the thread pool runs every item exactly once, in
// both hand-out orders, and two-ended hand-out gives the caller the front and worker 1 the back,
// each in order.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <vector>

#include "thread_pool.hpp"

using merge::dmdp::detail::ThreadPool;

namespace {

struct Chunk {
  std::size_t begin, end;
};

void check_pool(int threads, std::size_t n, std::size_t chunk, bool two_ended) {
  SCOPED_TRACE("threads " + std::to_string(threads) + " n " + std::to_string(n) + " chunk " +
               std::to_string(chunk) + (two_ended ? " two-ended" : " in turn"));
  ThreadPool pool;
  pool.resize(threads);
  ASSERT_EQ(pool.size(), threads);
  for (int round = 0; round < 20; ++round) {  // the pool is reused: a generation per call
    auto runs = std::make_unique<std::atomic<int>[]>(n);
    for (std::size_t i = 0; i < n; ++i) runs[i] = 0;
    std::vector<std::vector<Chunk>> by_worker(static_cast<std::size_t>(threads));
    std::atomic<bool> bad_worker{false};
    pool.parallel_for(
        n, chunk,
        [&](std::size_t begin, std::size_t end, int worker) {
          if (worker < 0 || worker >= threads) {
            bad_worker = true;
            return;
          }
          by_worker[static_cast<std::size_t>(worker)].push_back({begin, end});  // one writer each
          for (std::size_t i = begin; i < end; ++i) ++runs[i];
        },
        two_ended);
    ASSERT_FALSE(bad_worker);
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(runs[i].load(), 1) << "item " << i;
    for (int w = 0; w < threads; ++w) {
      const auto& chunks = by_worker[static_cast<std::size_t>(w)];
      for (const Chunk& c : chunks) {
        EXPECT_EQ(c.begin % chunk, 0u);
        EXPECT_EQ(c.end, std::min(n, c.begin + chunk));
      }
      const bool backwards = two_ended && w == 1;
      for (std::size_t i = 1; i < chunks.size(); ++i) {
        if (backwards) {
          EXPECT_LT(chunks[i].begin, chunks[i - 1].begin) << "worker 1";
        } else {
          EXPECT_GT(chunks[i].begin, chunks[i - 1].begin) << "worker " << w;
        }
      }
    }
    if (two_ended && threads == 2 && !by_worker[0].empty() && !by_worker[1].empty()) {
      EXPECT_LT(by_worker[0].back().begin, by_worker[1].back().begin);  // they met, not crossed
    }
  }
}

}  // namespace

TEST(ThreadPool, EveryItemRunsOnceInBothOrders) {
  for (int threads : {1, 2, 3, 4})
    for (std::size_t n : {1u, 2u, 7u, 100u, 1001u})
      for (std::size_t chunk : {1u, 3u, 16u})
        for (bool two_ended : {false, true}) check_pool(threads, n, chunk, two_ended);
}

TEST(ThreadPool, ResizeBetweenCallsKeepsWorking) {
  ThreadPool pool;
  for (int threads : {2, 1, 3, 2}) {
    pool.resize(threads);
    std::atomic<std::size_t> sum{0};
    pool.parallel_for(1000, 7, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) sum += i;
    }, true);
    EXPECT_EQ(sum.load(), 999u * 1000u / 2u) << "threads " << threads;
  }
}
