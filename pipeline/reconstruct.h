// `semrec reconstruct`: depth maps + class scores of a dataset → a labelled
// volume, meshes and previews. Stages: grid choice → data term → problem →
// solve (checkpointed, resumable) → outputs. Every output is written
// atomically into the output folder:
//   labels.vdb              labels + soft occupancies (engine/volume)
//   meshes/<label>.ply      one surface per occupied label
//   meshes/<a>__<b>.ply     interfaces between labels that touch (hidden ones too)
//   slices/*.png            label slices through the scene
//   summary.json            timings per stage, peak memory, solver summary, stats
//   options.json            the options used
//   checkpoint.solver       solver state while running (removed when done)
// A rerun into the same folder removes the `.ply`/`.obj` in meshes/ and the
// `.png` in slices/ that it did not write itself (an earlier run's other
// grid or labels); other files there are left alone.
//
//   ReconstructOptions options;  options.grid.voxel_size_m = 0.25;
//   ReconstructResult result = Reconstruct(LoadDataset("town"), "out", options);
//   fmt::print("{}\n", result.solver.BriefReport());
#pragma once

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dataterms/dataterm_options.h"
#include "engine/dataset/dataset.h"
#include "engine/volume/labeled_volume.h"
#include "pipeline/grid_choice.h"
#include "pipeline/object_placement.h"
#include "solvers/solver_options.h"

namespace semrec {

struct ReconstructOptions {
  // Which data term and its parameters.
  DataTermOptions dataterm;
  // Region, voxel size and up axis.
  GridChoiceOptions grid;
  // "isotropic", "urban" (priors/builtin_priors.h, scaled by `smoothness`) or
  // the path of a prior file (priors/prior_set.h).
  std::string prior = "isotropic";
  // Weight of the built-in priors: the cost of one voxel face of interface, in
  // units of one view's band cost β (> 0).
  double smoothness = 1.5;
  // Semantic term with a "ground" label: treat the region below the grid's
  // bottom face (along the up axis) as ground, i.e. the bottom voxels pay the
  // prior's cost of the face between them and ground underneath. The grid
  // would otherwise have a free (Neumann) boundary there, so that ground which
  // no camera sees along the grid's edges costs more as ground (its top face)
  // than as free space, and unseen ROI corners came out empty.
  bool ground_below_grid = true;
  // Object shape prior (.vdb of `semrec train-prior --object-meshes`; empty =
  // none) for the transition object_label → free, placed by object_pose
  // (pipeline/object_placement.h). Not for the TSDF term.
  std::filesystem::path object_prior;
  // Label of the reconstruction it is for (empty: the prior's own label).
  std::string object_label;
  // The labels whose transitions from the object use it; empty = every other
  // label. With "free" alone (the transition the prior was trained on) the
  // solver can dodge the prior's high cost away from the learned surface by
  // a thin layer of another label (car → clutter → free: two isotropic
  // faces); docs/benchmarks.md, "Object shape prior: a car".
  std::vector<std::string> object_transitions;
  // Where the object stands; unset = estimated from the data term
  // (pipeline/object_pose_estimate.h: one instance).
  std::optional<ObjectPose> object_pose;
  // Multiplier of the prior's distances, i.e. its weight against the data (> 0).
  double object_prior_scale = 1.0;
  // Solver options; checkpoint_path / resume_from are set by Reconstruct.
  SolverOptions solver;
  // Coarse-to-fine warm start (pipeline/coarse_to_fine.h): solve first on
  // grids with 2^k times larger voxels, k = coarse_levels..1, each started from
  // the upsampled result of the one before, and start the final solve from the
  // last; 0 = a cold solve at the final voxel size only (>= 0, <= 4).
  int coarse_levels = 2;
  // Iteration limit of each coarse solve (>= 1; cheap: a level has 1/8 the voxels).
  int coarse_iterations = 300;
  // Iterations between checkpoints (0 = none).
  int checkpoint_interval = 250;
  // Continue from out/checkpoint.solver when it exists.
  bool resume = false;
  // Which outputs to write besides labels.vdb and summary.json.
  bool write_meshes = true;
  bool write_interfaces = true;
  bool write_slices = true;
  // Memory limit in bytes for the estimate checked before any large
  // allocation (pipeline/memory_estimate.h); 0 = 80% of physical memory.
  std::int64_t max_memory_bytes = 0;
  // Set to stop the solve cleanly (a checkpoint is written, CancelledError raised).
  const std::atomic<bool>* cancel_flag = nullptr;

  bool Check(std::string* why) const;
  nlohmann::json ToJson() const;
  // ToJson() without the fields that change how the work is done but not
  // its result (the evidence budget: batches give bit-identical sums; the
  // checkpoint interval and resume: a resumed solve continues the same
  // iterations; the memory limit: it only refuses): what a cached result is
  // keyed on.
  nlohmann::json ResultSignature() const;
};

struct ReconstructResult {
  LabeledVolume volume;
  SolverSummary solver;
  nlohmann::json summary;  // what summary.json holds
};

// Throws ValueError for bad options or inputs, CancelledError when cancelled
// (after writing the checkpoint), IoError when outputs cannot be written.
ReconstructResult Reconstruct(const Dataset& dataset, const std::filesystem::path& out_dir,
                              const ReconstructOptions& options);

}  // namespace semrec
