// The simulation's thread pool (src/sim/tick_pool.hpp, private to the library, hence the path):
// every index once per loop, over many loops in a row (the generations of its ticket), and the
// exception of the lowest failing chunk.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../../src/sim/tick_pool.hpp"

namespace fleetform::sim {
namespace {

TEST(TickPool, RefusesFewerThanTwoThreads) {
  EXPECT_THROW(TickPool(1), std::invalid_argument);
  EXPECT_THROW(TickPool(0), std::invalid_argument);
}

TEST(TickPool, EveryIndexOncePerLoop) {
  for (int threads : {2, 3}) {
    TickPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<std::atomic<int>> hits(1000);
    // Loops of different sizes and grains one after the other, as the stages of many ticks.
    int loops = 0;
    for (int round = 0; round < 300; ++round) {
      for (std::size_t count :
           {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{1000}}) {
        for (std::size_t grain :
             {std::size_t{1}, std::size_t{5}, std::size_t{16}, std::size_t{2000}}) {
          pool.for_ranges(count, grain, [&](std::size_t begin, std::size_t end) {
            ASSERT_LT(begin, end);
            ASSERT_LE(end, count);
            ASSERT_LE(end - begin, grain);
            for (std::size_t i = begin; i < end; ++i) hits[i].fetch_add(1);
          });
          ++loops;
          for (std::size_t i = 0; i < hits.size(); ++i) {
            ASSERT_EQ(hits[i].exchange(0), i < count ? 1 : 0)
                << "index " << i << ", count " << count << ", grain " << grain;
          }
        }
      }
    }
    EXPECT_EQ(loops, 300 * 16);
    pool.for_ranges(0, 4, [](std::size_t, std::size_t) { FAIL() << "no work for an empty loop"; });
  }
}

// The first loop right after the constructor, before the worker thread has even started: the
// worker must still take its share of it (chunk 1 here), not only the loops published after it
// started. The caller's chunk waits (up to 2 s) for chunk 1 to be run by another thread; a
// worker that skipped the first loop leaves chunk 1 to the caller, after that wait.
TEST(TickPool, AWorkerThatStartsLateJoinsTheFirstLoop) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    TickPool pool(2);
    std::atomic<int> slot_of_chunk1{-1};
    pool.for_ranges(2, 1, [&](std::size_t begin, std::size_t) {
      if (begin == 1) {
        slot_of_chunk1.store(TickPool::thread_slot());
        return;
      }
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (slot_of_chunk1.load() < 0 && std::chrono::steady_clock::now() < until) {
        std::this_thread::yield();
      }
    });
    ASSERT_EQ(slot_of_chunk1.load(), 1) << "attempt " << attempt;
  }
}

TEST(TickPool, RethrowsTheLowestFailingChunkAfterAllFinished) {
  TickPool pool(2);
  for (int round = 0; round < 50; ++round) {
    std::atomic<int> ran{0};
    try {
      pool.for_ranges(100, 10, [&](std::size_t begin, std::size_t) {
        ran.fetch_add(1);
        if (begin == 30 || begin == 70) throw std::runtime_error("chunk " + std::to_string(begin));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "chunk 30");
    }
    EXPECT_EQ(ran.load(), 10);  // every chunk ran
    // The pool works on afterwards.
    std::atomic<std::size_t> sum{0};
    pool.for_ranges(10, 3, [&](std::size_t b, std::size_t e) { sum.fetch_add(e - b); });
    EXPECT_EQ(sum.load(), 10u);
  }
}

}  // namespace
}  // namespace fleetform::sim
