#include "engine/core/parallel.h"

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

namespace semrec {
namespace {

TEST(ParallelForEachIndex, RunsEveryIndexOnceWhenNothingFails) {
  std::vector<std::atomic<int>> runs(1000);
  ParallelForEachIndex(1000, [&](int i) { ++runs[static_cast<size_t>(i)]; });
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  ParallelForEachIndex(0, [](int) { FAIL() << "no item to run"; });
}

// Every third item from 7 on fails; whatever the thread count and the order
// the items ran in, the error is that of item 7, and every item below it ran.
TEST(ParallelForEachIndex, RethrowsTheLowestFailingIndexForAnyThreadCount) {
  for (int threads : {1, 2, 4, 8}) {
    for (int trial = 0; trial < 20; ++trial) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      std::vector<std::atomic<int>> runs(200);
      try {
        ParallelForEachIndex(200, [&](int i) {
          ++runs[static_cast<size_t>(i)];
          if (i >= 7 && i % 3 == 1) throw std::runtime_error("item " + std::to_string(i));
        });
        FAIL() << "expected an error";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()), "item 7") << threads << " threads";
      }
      for (int i = 0; i <= 7; ++i) EXPECT_EQ(runs[static_cast<size_t>(i)].load(), 1) << i;
    }
  }
}

TEST(ParallelForEachIndexUntilCancelled, CountsTheItemsACancelKeptFromRunning) {
  std::vector<std::atomic<int>> runs(100);
  EXPECT_EQ(ParallelForEachIndexUntilCancelled(100, nullptr, [&](int i) { ++runs[static_cast<size_t>(i)]; }), 0);
  for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  // Set before the loop: no item runs, every one is counted.
  std::atomic<bool> cancel{true};
  EXPECT_EQ(ParallelForEachIndexUntilCancelled(100, &cancel, [](int) { FAIL() << "an item ran"; }), 100);
  // Set while the last item runs: it finishes, and nothing was left out.
  cancel = false;
  int ran = 0;
  EXPECT_EQ(ParallelForEachIndexUntilCancelled(1, &cancel, [&](int) {
              cancel = true;
              ++ran;
            }),
            0);
  EXPECT_EQ(ran, 1);
  // On one thread every item after the one that cancels is left out, and
  // every item before it ran (in whatever order TBB hands them out).
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    cancel = false;
    std::vector<int> order;
    const int skipped = ParallelForEachIndexUntilCancelled(100, &cancel, [&](int i) {
      order.push_back(i);
      if (i == 9) cancel = true;
    });
    ASSERT_FALSE(order.empty());
    EXPECT_EQ(order.back(), 9);
    EXPECT_EQ(skipped + static_cast<int>(order.size()), 100);
  }
}

TEST(RethrowLowestIndexError, NullsAreSkipped) {
  std::vector<std::exception_ptr> errors(4);
  EXPECT_NO_THROW(RethrowLowestIndexError(errors));
  errors[3] = std::make_exception_ptr(std::runtime_error("three"));
  errors[1] = std::make_exception_ptr(std::runtime_error("one"));
  EXPECT_THROW(
      {
        try {
          RethrowLowestIndexError(errors);
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), "one");
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace semrec
