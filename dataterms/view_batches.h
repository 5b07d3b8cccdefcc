// Views in batches: the data terms load the evidence of as many consecutive
// views as fit a memory budget, then visit every block once per batch and,
// inside a block, the batch's views in dataset order. A voxel therefore sums
// its views in the same order as one view at a time would (same result, bit
// for bit), while the cost arrays go through the cache once per batch rather
// than once per view, and the maps of a batch are read and converted in
// parallel.
//
//   for (int first = 0; first < n; first = last) {
//     const int last = BatchEnd(dataset, first, bytes_per_pixel, options.evidence_budget_mib);
//     std::vector<Evidence> batch(last - first);
//     ForEachViewInParallel(first, last, [&](int v) { batch[v - first] = Load(v); });
//     ...
//   }
#pragma once

#include <cstddef>
#include <exception>
#include <vector>

#include <tbb/parallel_for.h>

#include "engine/dataset/dataset.h"

namespace semrec {

// One past the last view of the batch that starts at `first`: views are added
// while their pixels · bytes_per_pixel fit budget_mib; at least one view.
inline int BatchEnd(const Dataset& dataset, int first, std::size_t bytes_per_pixel,
                    double budget_mib) {
  const double budget = budget_mib * 1024.0 * 1024.0;
  const int n = static_cast<int>(dataset.views.size());
  double used = 0;
  int last = first;
  while (last < n) {
    const Camera& c = dataset.CameraOf(dataset.views[last]);
    const double bytes = static_cast<double>(c.width) * c.height * bytes_per_pixel;
    if (last > first && used + bytes > budget) break;
    used += bytes;
    ++last;
  }
  return last;
}

// fn(v) for v in [first, last) on TBB's threads; when some throw, rethrows the
// exception of the first failing view in dataset order (the message a user
// sees does not depend on the thread count).
template <typename Fn>
void ForEachViewInParallel(int first, int last, Fn&& fn) {
  std::vector<std::exception_ptr> errors(static_cast<size_t>(last - first));
  tbb::parallel_for(first, last, [&](int v) {
    try {
      fn(v);
    } catch (...) {
      errors[v - first] = std::current_exception();
    }
  });
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace semrec
