// Depth and confidence maps for every view of a dataset (docs/stereo.md):
// neighbours and depth range per view, the plane sweep (pass 1), then
// multi-view geometric consistency against the neighbours' maps and speckle
// removal (pass 2); written as depth/<stem>.exr and confidence/<stem>.exr
// under `dataset_root` (engine/dataset/semrec_dataset.h), atomically. Views
// whose two maps exist are skipped (resumable) unless options.overwrite.
//
//   DepthMapsSummary s = ComputeDepthMaps(dataset, "ws/dataset", options,
//       [](int done, int total) { return !g_cancel; });   // false: stop, CancelledError
//   fmt::print("{} views computed, {} skipped\n", s.computed, s.skipped);
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>

#include "engine/dataset/dataset.h"
#include "mvs/stereo/plane_sweep_options.h"

namespace semrec {

// Called after each view of each pass with (steps done, steps in all);
// returning false cancels: views under way finish (in the writing pass their
// maps are written whole), no view starts after it, and ComputeDepthMaps
// throws CancelledError, unless no view was left to start. Called from one
// thread at a time.
using StereoProgressCallback = std::function<bool(int done, int total)>;

struct DepthMapsSummary {
  int computed = 0;             // views whose maps were written
  int skipped = 0;              // views whose maps existed
  int without_neighbors = 0;    // views left out: no neighbour view found
  std::int64_t valid_px = 0;    // pixels with depth over the written maps
  std::int64_t total_px = 0;    // pixels of the written maps
  double seconds = 0.0;
};

// Throws ValueError for options that fail Check(), IoError / ValueError from
// the image readers (naming the file), CancelledError when the callback says so.
// Views run in parallel (TBB); the maps do not depend on the thread count.
DepthMapsSummary ComputeDepthMaps(const Dataset& dataset, const std::filesystem::path& dataset_root,
                                  const PlaneSweepOptions& options,
                                  const StereoProgressCallback& callback = {});

}  // namespace semrec
