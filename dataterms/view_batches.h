// Views in batches: the data terms load the evidence of as many consecutive
// views as fit a memory budget, then visit every block once per batch and,
// inside a block, the batch's views in dataset order. A voxel therefore sums
// its views in the same order as one view at a time would (same result, bit
// for bit), while the cost arrays go through the cache once per batch rather
// than once per view, and the maps of a batch are read and converted in
// parallel.
//
//   ViewEvidenceStats stats = AccumulateInBatches<MyEvidence>(
//       dataset, layout, bytes_per_pixel, options.evidence_budget_mib, progress,
//       [&](int vi) { return Load(vi); },                      // in parallel over views
//       [&](int b, bool first, const std::vector<MyEvidence>& batch,
//           const std::vector<ViewProjector>& views) { ... });  // in parallel over blocks
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dataterms/block_volume.h"
#include "dataterms/view_evidence.h"
#include "dataterms/voxel_projection.h"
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

// The loop both accumulations share. For each batch: load(vi) -> Evidence
// (which has a `stats` member) for its views in parallel, then visit(b,
// first_batch, batch, projectors) for every block, in Morton order, each
// block by one task, the batch in dataset order; progress(vi + 1, total)
// after each view of the batch. With no views, every block is visited once
// with an empty batch, so that visit can initialize a block when
// first_batch is set. Returns the views' stats summed in dataset order.
template <typename Evidence, typename Load, typename Visit>
ViewEvidenceStats AccumulateInBatches(const Dataset& dataset, const BlockLayout& layout,
                                      std::size_t bytes_per_pixel, double budget_mib,
                                      const std::function<void(int, int)>& progress, Load&& load,
                                      Visit&& visit) {
  const std::vector<int> order = layout.MortonOrder();
  const int total = static_cast<int>(dataset.views.size());
  ViewEvidenceStats stats;
  for (int first = 0; first < total || (first == 0 && total == 0);) {
    const int last = total == 0 ? 0 : BatchEnd(dataset, first, bytes_per_pixel, budget_mib);
    std::vector<Evidence> batch(static_cast<size_t>(last - first));
    ForEachViewInParallel(first, last, [&](int vi) { batch[vi - first] = load(vi); });
    std::vector<ViewProjector> projectors;
    for (int vi = first; vi < last; ++vi) {
      stats += batch[vi - first].stats;
      projectors.emplace_back(dataset.CameraOf(dataset.views[vi]), dataset.views[vi].cam_from_world);
    }
    tbb::parallel_for(tbb::blocked_range<int>(0, layout.num_blocks()),
                      [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i < range.end(); ++i) visit(order[i], first == 0, batch, projectors);
    });
    if (progress)
      for (int vi = first; vi < last; ++vi) progress(vi + 1, total);
    if (total == 0) break;
    first = last;
  }
  return stats;
}

}  // namespace semrec
