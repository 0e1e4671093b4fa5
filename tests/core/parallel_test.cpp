#include "ird/core/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace ird {
namespace {

TEST(ParallelFor, EveryIndexOnceWithOwnThreadsOrAPool) {
  ThreadPool pool(3);
  for (const Execution& e :
       {Execution{1, false}, Execution{4, false}, Execution{4, false, &pool}, Execution{0, false, &pool}}) {
    std::vector<std::atomic<int>> hits(1000);
    parallel_for(1000, e, [&](int i) { hits[static_cast<std::size_t>(i)]++; });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
  parallel_for(0, {2, false, &pool}, [](int) { FAIL() << "no work for n = 0"; });
}

TEST(ParallelFor, PoolWorkersAreBorrowedSoBusyOrNestedCallsNeverWait) {
  // One worker, eight callers at once, each with nested loops: when the worker is busy the
  // callers do the work themselves, so everything finishes.
  ThreadPool pool(1);
  std::atomic<long> sum{0};
  std::vector<std::thread> callers;
  for (int c = 0; c < 8; ++c)
    callers.emplace_back([&] {
      parallel_for(20, {2, false, &pool}, [&](int i) {
        parallel_for(10, {2, false, &pool}, [&](int j) { sum += i * 10 + j; });
      });
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(sum.load(), 8L * (199 * 200 / 2));
}

TEST(ParallelFor, TheFirstExceptionIsRethrownAfterEveryBodyReturned) {
  ThreadPool pool(2);
  for (const Execution& e : {Execution{1, false}, Execution{3, false}, Execution{3, false, &pool}}) {
    std::atomic<int> running{0}, after{0};
    try {
      parallel_for(200, e, [&](int i) {
        ++running;
        if (i == 17) {
          --running;
          throw std::runtime_error("seventeen");
        }
        std::this_thread::sleep_for(std::chrono::microseconds(50));
        --running;
      });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& x) {
      EXPECT_STREQ(x.what(), "seventeen");
      after = running.load();
    }
    EXPECT_EQ(after.load(), 0);  // no body still running when parallel_for returned
  }
}

}  // namespace
}  // namespace ird
