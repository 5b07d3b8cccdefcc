// Accumulating the unary data costs ρ^i_s of a dataset's views over a grid:
// the TV-Flux term (two labels: free, occupied) and the semantic term (all
// labels of the dataset, sky included). docs/dataterms.md gives the formulas.
//
//   DataTermOptions options;                       // semantic by default
//   UnaryVolume costs = AccumulateUnaries(dataset, spec, options);
//   float rho = costs.Cost({10, 4, 3}, /*label=*/2);
//   SEMREC_LOG_INFO("{} valid depths, {} sky pixels", costs.stats.valid_depth, costs.stats.sky);
//
// Views are processed in batches that fit DataTermOptions::evidence_budget_mib
// (view_batches.h); TBB runs over blocks, each written by one task, and a block
// visits the batch's views in dataset order, so every voxel sums its views in
// dataset order: the result is the same, bit for bit, for any thread count and
// any budget. docs/dataterms.md, "Accumulation", says how blocks are settled
// without visiting their voxels where the views allow it.
#pragma once

#include <functional>
#include <vector>

#include "dataterms/block_volume.h"
#include "dataterms/dataterm_options.h"
#include "dataterms/view_evidence.h"
#include "engine/dataset/dataset.h"

namespace semrec {

struct UnaryVolume {
  BlockLayout layout;
  int num_labels = 0;       // 2 for TV-Flux (free, occupied); L + 1 for semantic
  BlockFloats costs;         // (b * num_labels + label) * kDataBlockVoxels + v
  std::vector<std::uint8_t> observed;  // b * kDataBlockVoxels + v: some view constrained it
  ViewEvidenceStats stats;   // summed over views

  float Cost(const Eigen::Vector3i& ijk, int label) const;
  const float* BlockCosts(int b, int label) const {
    return &costs[(static_cast<size_t>(b) * num_labels + label) * kDataBlockVoxels];
  }
};

// Called after each view with (views done, views total); may throw
// CancelledError to stop.
using ViewProgress = std::function<void(int done, int total)>;

// TV-Flux or semantic (options.kind); throws ValueError for kTsdf, invalid
// options, or bad maps (see MakeViewEvidence). The maps come from the views'
// files, or from `maps` when it is set (the same costs for the same maps).
UnaryVolume AccumulateUnaries(const Dataset& dataset, const GridSpec& spec,
                              const DataTermOptions& options, const ViewProgress& progress = {},
                              const ViewMapSource& maps = {});

// The costs one view adds to one voxel at depth z_m when its pixel has
// evidence `ev` at index `pixel` (exposed for tests and the ray-potential
// seam): adds num_labels increments to out[l * stride]; false when the view
// says nothing about this voxel. The view's clearance is part of it; the free
// space around the camera centres (camera_free_radius_voxels) is not: it is
// added once per view after the accumulation, not per pixel.
bool AddViewCosts(const ViewEvidence& ev, int pixel, double z_m, double voxel_size_m,
                  const DataTermOptions& options, int num_labels, float* out, size_t stride);

}  // namespace semrec
