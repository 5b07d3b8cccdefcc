#include "pipeline/memory_estimate.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "dataterms/block_volume.h"
#include "engine/core/errors.h"
#include "engine/core/memory.h"

namespace semrec {
namespace {

double MiB(std::int64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

}  // namespace

std::string MemoryEstimate::Breakdown() const {
  std::string text =
      fmt::format("data term {:.0f} MiB, problem {:.0f} MiB, solver {:.0f} MiB, outputs {:.0f} MiB",
                  MiB(dataterm_bytes), MiB(problem_bytes), MiB(solver_bytes), MiB(output_bytes));
  if (object_prior_bytes > 0) text += fmt::format(", object prior {:.0f} MiB", MiB(object_prior_bytes));
  return text;
}

MemoryEstimate EstimateReconstructMemory(const GridSpec& spec, int num_labels, int num_slots,
                                         DataTermKind kind, bool half_precision) {
  const BlockLayout layout(spec);
  const std::int64_t v = static_cast<std::int64_t>(layout.num_blocks()) * kDataBlockVoxels;
  const std::int64_t n = num_labels, s = num_slots;
  MemoryEstimate e;
  // Dense labels (int32) and one float occupancy per label, plus the OpenVDB
  // grids built from them (about the same again for a dense volume).
  e.output_bytes = 2 * spec.num_voxels() * (4 + 4 * n);
  if (kind == DataTermKind::kTsdf) {
    e.dataterm_bytes = v * 8;  // tsdf + weight
    return e;
  }
  e.dataterm_bytes = v * (4 * n + 1);  // costs + observed flag
  e.problem_bytes = v * (4 * n + 1);   // costs + active flag
  if (n == 2) {
    // Two-label fast path: u, ū and the smoothness duals.
    e.solver_bytes = v * 4 * (2 + 3 * s);
  } else {
    // x, x̄ (2N), transitions x^{ij} (3N²), smoothness duals (3S), the two
    // marginalisation multipliers (6N) — docs/solver.md, "Memory layout".
    const std::int64_t wide = 3 * n * n + 3 * s;  // stored in 16 bits in half precision
    e.solver_bytes = v * (4 * (2 * n + 6 * n) + (half_precision ? 2 : 4) * wide);
  }
  return e;
}

std::int64_t EstimateObjectPriorMemory(const ObjectPrior& prior, double scale, const GridSpec& spec) {
  const std::int64_t m = prior.num_directions();
  const std::int64_t loaded = 4 * static_cast<std::int64_t>(prior.slot.size() + prior.distances.size());
  // The placed prior volume in voxels of the grid: a (across) x b x c (up).
  const double to_voxels = scale * prior.grid.voxel_size_m / spec.voxel_size_m;
  const double a = prior.grid.dims.x() * to_voxels, b = prior.grid.dims.y() * to_voxels;
  const double c = prior.grid.dims.z() * to_voxels;
  const double across = a * b + (a + b) + 1.0;  // area + perimeter / 2 + 1
  const BlockLayout layout(spec);
  const std::int64_t v = static_cast<std::int64_t>(layout.num_blocks()) * kDataBlockVoxels;
  const double placed = std::min(static_cast<double>(v), across * std::floor(c + 1.0));
  return loaded + 4 * v + 4 * m * static_cast<std::int64_t>(std::ceil(placed));
}

void CheckMemoryBudget(const MemoryEstimate& estimate, std::int64_t limit_bytes,
                       const GridSpec& spec) {
  std::int64_t limit = limit_bytes;
  if (limit <= 0) limit = static_cast<std::int64_t>(0.8 * static_cast<double>(PhysicalMemoryBytes()));
  if (limit <= 0 || estimate.total() <= limit) return;
  // Memory grows with the voxel count, i.e. with 1/voxel³.
  const double factor = std::cbrt(static_cast<double>(estimate.total()) / limit) * 1.05;
  throw ValueError(fmt::format(
      "reconstruct needs about {:.0f} MiB ({}) for a {}x{}x{} grid but the limit is {:.0f} MiB; "
      "use a coarser voxel size (--voxel-size {:.3g} would fit), a smaller region (--roi), or "
      "the octree mode",
      MiB(estimate.total()), estimate.Breakdown(), spec.dims.x(), spec.dims.y(), spec.dims.z(),
      MiB(limit), spec.voxel_size_m * factor));
}

}  // namespace semrec
