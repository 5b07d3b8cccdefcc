// Parallel loops whose failure does not depend on scheduling.
//
//   ParallelForEachIndex(num_views, [&](int v) { images[v] = LoadImage(paths[v]); });
//
// When several items fail (two unreadable images), tbb::parallel_for rethrows
// whichever exception came first, so the message a user sees would change with
// the thread count. Here each item's exception is kept and the one of the
// lowest index is rethrown: the same error for any thread count. After a
// failure only items of lower index still start (one of them may fail first),
// so a failing run does not do all the remaining work.
//
//   const int skipped = ParallelForEachIndexUntilCancelled(n, &flag, body);
//   if (skipped > 0) throw CancelledError(...);   // some item never ran
//
// A cancellable loop starts no item once the flag is set and says how many it
// left out: a flag that turns while the last items run cancels nothing.
#pragma once

#include <atomic>
#include <exception>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace semrec {

// Rethrows the first non-null exception of `errors`; returns when all are null.
inline void RethrowLowestIndexError(const std::vector<std::exception_ptr>& errors) {
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// Runs body(i) for i in [0, n), one task per index. Rethrows the exception of
// the lowest failing index; the lowest failing index always runs, because an
// item is skipped only when an item of lower index has already failed.
template <typename Body>
void ParallelForEachIndex(int n, Body body) {
  if (n <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(n));
  std::atomic<int> lowest_failed{n};
  tbb::parallel_for(
      tbb::blocked_range<int>(0, n, 1),
      [&](const tbb::blocked_range<int>& range) {
        for (int i = range.begin(); i < range.end(); ++i) {
          if (i > lowest_failed.load()) continue;
          try {
            body(i);
          } catch (...) {
            errors[static_cast<size_t>(i)] = std::current_exception();
            int seen = lowest_failed.load();
            while (i < seen && !lowest_failed.compare_exchange_weak(seen, i)) {
            }
          }
        }
      },
      tbb::simple_partitioner());
  RethrowLowestIndexError(errors);
}

// ParallelForEachIndex, but an item whose turn comes after *cancel turned
// true (null: never) does not run. Returns how many items did not run for
// that reason: 0 means every item ran, whenever the flag turned. A failure
// still rethrows as above.
template <typename Body>
int ParallelForEachIndexUntilCancelled(int n, const std::atomic<bool>* cancel, Body body) {
  std::atomic<int> skipped{0};
  ParallelForEachIndex(n, [&](int i) {
    if (cancel && cancel->load()) {
      ++skipped;
      return;
    }
    body(i);
  });
  return skipped.load();
}

}  // namespace semrec
