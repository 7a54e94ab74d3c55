// The ThreadSanitizer run of `make test-full` (scripts/test_full.sh) only finds races when oneTBB
// really runs loop bodies on two threads at once. This test, picked by its `*Parallel*` filter,
// fails when it does not: e.g. a test leaving a one-thread tbb::global_control behind, or a
// scheduler that never wakes its workers.
#include <gtest/gtest.h>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/partitioner.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace fcplan {
namespace {

// Two loop items that each wait for the other to start: they can only both meet when two threads
// run them at the same time. Only atomics are shared, so the test itself gives TSan nothing to report.
TEST(Parallel, TwoLoopItemsRunAtTheSameTimeOnTwoThreads) {
  if (tbb::info::default_concurrency() < 2) GTEST_SKIP() << "one core: oneTBB cannot run two items at once";
  std::atomic<int> started{0};
  std::atomic<int> met{0};
  tbb::parallel_for(tbb::blocked_range<int>(0, 2, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {  // one item per chunk: grainsize 1, simple_partitioner
      started.fetch_add(1);
      // Generous: a sleeping worker under TSan on a loaded machine can take a while to wake.
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      while (started.load() < 2 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
      if (started.load() >= 2) met.fetch_add(1);
    }
  }, tbb::simple_partitioner{});
  EXPECT_EQ(met.load(), 2) << "the two items never ran at the same time: oneTBB used one thread";
}

}  // namespace
}  // namespace fcplan
