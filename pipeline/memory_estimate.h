// The memory guard of `semrec reconstruct`: before allocating, estimate what
// the grid, labels and options will need, and refuse with the estimate and a
// coarser voxel size that would fit, instead of being killed by the kernel.
//
//   MemoryEstimate e = EstimateReconstructMemory(spec, 5, 10, DataTermKind::kSemantic, false);
//   CheckMemoryBudget(e, /*limit_bytes=*/0, spec);   // 0 = 80% of physical memory
#pragma once

#include <cstdint>
#include <string>

#include "dataterms/dataterm_options.h"
#include "engine/volume/grid_spec.h"
#include "priors/object_prior.h"

namespace semrec {

struct MemoryEstimate {
  std::int64_t dataterm_bytes = 0;  // unary costs (or TSDF values and weights)
  std::int64_t problem_bytes = 0;   // the labelling problem's copy of the costs
  std::int64_t solver_bytes = 0;    // the solver's iteration variables
  std::int64_t output_bytes = 0;    // dense labels/occupancies and the OpenVDB volume
  std::int64_t object_prior_bytes = 0;  // an object shape prior: its volume and the polytopes
  std::int64_t total() const {
    return dataterm_bytes + problem_bytes + solver_bytes + output_bytes + object_prior_bytes;
  }
  // "data term 12 MiB, problem 12 MiB, solver 350 MiB, outputs 40 MiB"
  // (", object prior 130 MiB" when there is one).
  std::string Breakdown() const;
};

// `num_slots`: dual 3-vectors per voxel of the prior (Minkowski summands over
// all label pairs). Counts whole 8³ blocks, as the stages allocate them.
MemoryEstimate EstimateReconstructMemory(const GridSpec& spec, int num_labels, int num_slots,
                                         DataTermKind kind, bool half_precision);

// What an object shape prior adds, placed at `scale` in a grid laid out by
// `spec` (any position and yaw): the prior as loaded, and in the problem a
// polytope slot per voxel plus num_directions distances for every voxel
// inside the placed prior volume. That count is bounded for any yaw by the
// lattice-point bound of a convex region (area + perimeter / 2 + 1, in
// voxels) across times the layers along the up axis.
std::int64_t EstimateObjectPriorMemory(const ObjectPrior& prior, double scale, const GridSpec& spec);

// Throws ValueError when the estimate exceeds `limit_bytes` (0 = 80% of the
// machine's physical memory), naming the estimate, the limit, and a voxel
// size, a smaller region or the octree mode that would fit.
void CheckMemoryBudget(const MemoryEstimate& estimate, std::int64_t limit_bytes,
                       const GridSpec& spec);

}  // namespace semrec
