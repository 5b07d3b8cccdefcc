#include "pipeline/reconstruct.h"

#include <algorithm>
#include <optional>

#include <fmt/format.h>

#include "dataterms/tsdf.h"
#include "dataterms/unary_volume.h"
#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/core/memory.h"
#include "engine/mesh/mesh_volume.h"
#include "engine/version.h"
#include "engine/volume/volume_io.h"
#include "pipeline/coarse_to_fine.h"
#include "pipeline/memory_estimate.h"
#include "pipeline/object_pose_estimate.h"
#include "pipeline/slices.h"
#include "priors/builtin_priors.h"
#include "priors/prior_set.h"
#include "solvers/solver.h"

namespace semrec {
namespace fs = std::filesystem;
namespace {

// The labels a data term reconstructs: two for TV-Flux/TSDF, the dataset's otherwise.
LabelSet ResultLabels(const Dataset& dataset, DataTermKind kind) {
  if (kind == DataTermKind::kSemantic) return dataset.labels;
  LabelSet labels;
  labels.Add("occupied", {200, 200, 200});
  return labels;
}

PriorSet LoadPriors(const ReconstructOptions& options, const LabelSet& labels, int up_axis) {
  if (IsBuiltinPriorName(options.prior))
    return BuiltinPrior(options.prior, labels, options.smoothness, up_axis);
  PriorSet priors = ReadPriorFile(options.prior);
  if (priors.num_labels() != labels.size())
    throw ValueError(fmt::format("{}: the prior has {} labels but the reconstruction has {}",
                                 options.prior, priors.num_labels(), labels.size()));
  return priors;
}

// The unary of a bottom voxel when ground lies below the grid: label i pays
// φ(ground → i) for the face with normal +up (from the ground below into it).
std::vector<float> GroundBelowCosts(const ReconstructOptions& options, const LabelSet& labels,
                                    const PriorSet& priors, int up_axis) {
  const int ground = labels.Find("ground");
  if (!options.ground_below_grid || options.dataterm.kind != DataTermKind::kSemantic ||
      ground < 0)
    return {};
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  up[up_axis] = 1.0;
  std::vector<float> out(labels.size(), 0.0f);
  for (int i = 0; i < labels.size(); ++i)
    if (i != ground) out[i] = static_cast<float>(priors.Cost(ground, i, up));
  return out;
}

// An object prior placed for one label of the reconstruction.
struct ObjectUse {
  ObjectPlacement placement;
  int label = 0;
  std::vector<int> others;  // transitions label → others
};

LabelingProblem BuildProblem(const UnaryVolume& costs, PriorSet priors,
                             const std::vector<float>& bottom_costs, const ObjectUse* object,
                             std::int64_t* object_voxels = nullptr) {
  const int up_axis = costs.layout.spec().up_axis;
  LabelingProblem problem(costs.num_labels, std::move(priors));
  const BlockLayout& layout = costs.layout;
  for (int b = 0; b < layout.num_blocks(); ++b) {
    const int index = problem.AddBlock(layout.coord(b));
    SEMREC_CHECK(index == b, "block {} added as {}", b, index);
    for (int v = 0; v < kDataBlockVoxels; ++v) {
      const Eigen::Vector3i ijk = layout.Voxel(b, v);
      if (!layout.Inside(b, v)) {
        problem.SetActive(ijk, false);
        continue;
      }
      const bool bottom = !bottom_costs.empty() && ijk[up_axis] == 0;
      for (int l = 0; l < costs.num_labels; ++l)
        problem.SetDataCost(ijk, l, costs.BlockCosts(b, l)[v] + (bottom ? bottom_costs[l] : 0.0f));
    }
  }
  if (object) {
    const std::int64_t n = object->placement.AddTo(layout.spec(), object->label, object->others, &problem);
    if (object_voxels) *object_voxels = n;
    if (n == 0)
      SEMREC_LOG_WARN("the object prior volume covers no voxel of the {:.3f} m grid; check --object-pose",
                      layout.spec().voxel_size_m);
  }
  return problem;
}

LabeledVolume SolutionToVolume(const LabelingSolution& solution, const BlockLayout& layout,
                               const LabelSet& labels) {
  const GridSpec& spec = layout.spec();
  const size_t n = static_cast<size_t>(spec.num_voxels());
  const int num_labels = solution.num_labels;
  std::vector<std::int32_t> dense(n, 0);
  std::vector<std::vector<float>> occupancy(num_labels, std::vector<float>(n, 0.0f));
  for (int b = 0; b < layout.num_blocks(); ++b)
    for (int v = 0; v < kDataBlockVoxels; ++v) {
      if (!layout.Inside(b, v)) continue;
      const size_t i = static_cast<size_t>(spec.LinearIndex(layout.Voxel(b, v)));
      dense[i] = solution.labels[static_cast<size_t>(b) * kDataBlockVoxels + v];
      for (int l = 0; l < num_labels; ++l)
        occupancy[l][i] = std::clamp(
            solution.soft[(static_cast<size_t>(b) * num_labels + l) * kDataBlockVoxels + v], 0.0f,
            1.0f);
    }
  return LabeledVolume::FromDense(spec, dense, labels, occupancy);
}

// Removes the files with one of `extensions` in `dir` that this run did not
// write: a rerun into the same --out (another grid, a label now empty)
// would otherwise leave the previous run's slices and meshes beside the new.
void RemoveStaleOutputs(const fs::path& dir, const std::vector<fs::path>& written,
                        std::initializer_list<const char*> extensions) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    const std::string ext = e.path().extension().string();
    if (std::none_of(extensions.begin(), extensions.end(), [&](const char* x) { return ext == x; })) continue;
    if (std::none_of(written.begin(), written.end(),
                     [&](const fs::path& w) { return w.filename() == e.path().filename(); }))
      stale.push_back(e.path());
  }
  for (const fs::path& p : stale) {
    SEMREC_LOG_INFO("removing {} of an earlier run", p.string());
    fs::remove(p, ec);
  }
}

nlohmann::json WriteMeshes(const LabeledVolume& volume, const fs::path& dir, bool interfaces) {
  MeshVolumeOptions options;
  options.out_dir = dir;
  options.interfaces = interfaces;
  nlohmann::json out = nlohmann::json::array();
  std::vector<fs::path> written;
  for (const MeshedPart& part : MeshVolumeToFiles(volume, options).parts) {
    written.insert(written.end(), part.files.begin(), part.files.end());
    if (part.files.empty()) continue;
    out.push_back({{"name", part.name}, {"area_m2", part.area_m2},
                   {"triangles", part.triangles}, {"file", part.files.front().filename().string()}});
  }
  RemoveStaleOutputs(dir, written, {".ply", ".obj"});
  return out;
}

// Solves coarse_levels grids of 2^k times larger voxels, coarsest first, each
// warm-started from the one before; returns the initial primal for `spec`.
std::vector<float> CoarseWarmStart(const Dataset& dataset, const GridSpec& spec,
                                   const ReconstructOptions& options, const PriorSet& priors,
                                   const std::vector<float>& bottom_costs, const ObjectUse* object,
                                   nlohmann::json* summary) {
  std::vector<GridSpec> specs{spec};
  for (int l = 0; l < options.coarse_levels; ++l) specs.push_back(CoarserGrid(specs.back()));
  std::vector<float> warm;
  *summary = nlohmann::json::array();
  for (int l = options.coarse_levels; l >= 1; --l) {
    const UnaryVolume costs = AccumulateUnaries(dataset, specs[l], options.dataterm);
    const LabelingProblem problem = BuildProblem(costs, priors, bottom_costs, object);
    SolverOptions solver = options.solver;
    solver.max_iterations = options.coarse_iterations;
    solver.checkpoint_interval = 0;
    solver.checkpoint_path.clear();
    solver.resume_from.clear();
    solver.progress_callback = nullptr;
    solver.initial_primal = std::move(warm);
    SolverSummary result;
    const LabelingSolution solution = Solve(solver, problem, &result);
    if (result.termination == TerminationType::kCancelled)
      throw CancelledError(fmt::format("interrupted in the coarse solve at {:.3f} m voxels",
                                       specs[l].voxel_size_m));
    SEMREC_LOG_INFO("coarse level {:.3f} m: {}", specs[l].voxel_size_m, result.BriefReport());
    summary->push_back({{"voxel_size_m", specs[l].voxel_size_m},
                        {"dims", {specs[l].dims.x(), specs[l].dims.y(), specs[l].dims.z()}},
                        {"report", result.BriefReport()}});
    warm = UpsampleSoft(solution, costs.layout, BlockLayout(specs[l - 1]));
  }
  return warm;
}

nlohmann::json StatsJson(const ViewEvidenceStats& s) {
  return {{"pixels", s.pixels}, {"valid_depth", s.valid_depth},
          {"missing_depth", s.missing_depth}, {"beyond_max_depth", s.beyond_max},
          {"sky", s.sky}};
}

}  // namespace

ReconstructResult Reconstruct(const Dataset& dataset, const fs::path& out_dir,
                              const ReconstructOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (dataset.views.empty())
    throw ValueError(fmt::format("{}: the dataset has no views", dataset.source.string()));
  TimerRegistry timers;
  nlohmann::json summary;
  summary["producer"] = "semrec reconstruct " SEMREC_VERSION;
  summary["dataset"] = dataset.source.string();
  summary["options"] = options.ToJson();
  WriteTextFileAtomically(out_dir / "options.json", summary["options"].dump(2) + "\n");

  GridSpec spec;
  {
    ScopedTimer t("grid", timers);
    spec = ChooseGrid(dataset, options.grid);
  }
  summary["grid"] = spec.ToJson();
  SEMREC_LOG_INFO("grid {}x{}x{} voxels of {:.3f} m ({} views, data term {})", spec.dims.x(),
                  spec.dims.y(), spec.dims.z(), spec.voxel_size_m, dataset.views.size(),
                  DataTermKindName(options.dataterm.kind));
  const LabelSet labels = ResultLabels(dataset, options.dataterm.kind);
  // Read the prior before the long data term so that a bad one fails at once.
  std::optional<PriorSet> priors;
  if (options.dataterm.kind != DataTermKind::kTsdf) priors = LoadPriors(options, labels, spec.up_axis);
  std::optional<ObjectUse> object;
  if (!options.object_prior.empty()) {
    object = ObjectUse{ObjectPlacement::Load(options.object_prior, options.object_pose.value_or(ObjectPose{}),
                                             options.object_prior_scale), 0, {}};
    for (const std::string& other : options.object_transitions) {
      const int l = labels.Find(other);
      if (l < 0)
        throw ValueError(fmt::format("object prior transitions: '{}' is not a label of the reconstruction", other));
      object->others.push_back(l);
    }
    const std::string name =
        options.object_label.empty() ? object->placement.prior().object_label : options.object_label;
    object->label = labels.Find(name);
    if (object->label <= 0 ||
        std::find(object->others.begin(), object->others.end(), object->label) != object->others.end()) {
      std::string names;
      for (int l = 1; l < labels.size(); ++l) names += (l > 1 ? ", " : "") + labels[l].name;
      throw ValueError(fmt::format("{}: object label '{}' is not an occupied label of the reconstruction ({})",
                                   options.object_prior.string(), name, names));
    }
    if (object->others.empty())
      for (int l = 0; l < labels.size(); ++l)
        if (l != object->label) object->others.push_back(l);
  }
  {
    // Refuse before allocating rather than be killed by the kernel.
    int slots = 0;
    if (priors)
      for (int i = 0; i < priors->num_labels(); ++i)
        for (int j = i + 1; j < priors->num_labels(); ++j)
          slots += static_cast<int>(priors->Get(i, j).summands.size());
    MemoryEstimate estimate =
        EstimateReconstructMemory(spec, labels.size(), slots, options.dataterm.kind,
                                  options.solver.half_precision_storage);
    if (object)
      estimate.object_prior_bytes =
          EstimateObjectPriorMemory(object->placement.prior(), object->placement.pose().scale, spec);
    summary["memory_estimate_bytes"] = estimate.total();
    CheckMemoryBudget(estimate, options.max_memory_bytes, spec);
  }

  ReconstructResult result;
  if (options.dataterm.kind == DataTermKind::kTsdf) {
    ScopedTimer t("data term", timers);
    Progress progress("tsdf", dataset.views.size());
    TsdfVolume tsdf = IntegrateTsdf(dataset, spec, options.dataterm,
                                    [&](int, int) { progress.Advance(); });
    result.volume = TsdfToVolume(tsdf);
    summary["dataterm_stats"] = StatsJson(tsdf.stats);
  } else {
    UnaryVolume costs;
    {
      ScopedTimer t("data term", timers);
      Progress progress("data term", dataset.views.size());
      costs = AccumulateUnaries(dataset, spec, options.dataterm,
                                [&](int, int) { progress.Advance(); });
    }
    summary["dataterm_stats"] = StatsJson(costs.stats);
    std::string pose_how = "given";
    if (object && !options.object_pose) {
      object->placement.set_pose(
          EstimateObjectPose(costs, object->label, labels.Find("ground"), object->placement.prior(), &pose_how));
      SEMREC_LOG_INFO("object prior pose estimated: {}", pose_how);
    }
    const fs::path checkpoint = out_dir / "checkpoint.solver";
    const bool resuming = options.resume && fs::exists(checkpoint);
    const std::vector<float> bottom_costs =
        GroundBelowCosts(options, labels, *priors, spec.up_axis);
    std::vector<float> warm;
    if (options.coarse_levels > 0 && !resuming) {
      ScopedTimer t("coarse", timers);
      nlohmann::json levels;
      warm = CoarseWarmStart(dataset, spec, options, *priors, bottom_costs, object ? &*object : nullptr,
                             &levels);
      summary["coarse_levels"] = levels;
    }
    std::int64_t object_voxels = 0;
    LabelingProblem problem = [&] {
      ScopedTimer t("problem", timers);
      return BuildProblem(costs, std::move(*priors), bottom_costs, object ? &*object : nullptr,
                          &object_voxels);
    }();
    if (object)
      summary["object_prior"] = {{"file", options.object_prior.string()},
                                 {"label", labels[object->label].name},
                                 {"pose", object->placement.pose().ToString()},
                                 {"pose_from", pose_how},
                                 {"transitions", [&] {
                                    std::vector<std::string> names;
                                    for (int l : object->others) names.push_back(labels[l].name);
                                    return names;
                                  }()},
                                 {"voxels", object_voxels}};
    SolverOptions solver = options.solver;
    solver.initial_primal = std::move(warm);
    solver.checkpoint_interval = options.checkpoint_interval;
    solver.checkpoint_path = checkpoint;
    solver.cancel_flag = options.cancel_flag;
    if (resuming) {
      solver.resume_from = checkpoint;
      SEMREC_LOG_INFO("resuming from {}", checkpoint.string());
    }
    Progress progress("solve", static_cast<std::uint64_t>(solver.max_iterations));
    int reported = 0;
    solver.progress_callback = [&](const IterationSummary& it) {
      progress.Advance(static_cast<std::uint64_t>(std::max(0, it.iteration - reported)));
      reported = it.iteration;
    };
    LabelingSolution solution;
    {
      ScopedTimer t("solve", timers);
      solution = Solve(solver, problem, &result.solver);
    }
    progress.Finish();
    if (result.solver.termination == TerminationType::kCancelled)
      throw CancelledError(fmt::format("interrupted at iteration {}; checkpoint in {}; rerun "
                                       "with --resume to continue",
                                       result.solver.iterations, checkpoint.string()));
    SEMREC_LOG_INFO("{}", result.solver.BriefReport());
    result.volume = SolutionToVolume(solution, costs.layout, labels);
    summary["solver"] = {{"report", result.solver.BriefReport()},
                         {"termination", TerminationTypeName(result.solver.termination)},
                         {"iterations", result.solver.iterations},
                         {"state_bytes", result.solver.state_bytes}};
    if (const IterationSummary* last = result.solver.final())
      summary["solver"].update({{"energy", last->primal_energy}, {"gap", last->relative_gap},
                                {"residual", last->max_residual}});
  }

  result.volume.SetMetadata({std::string("semrec reconstruct ") + SEMREC_VERSION,
                             summary["options"].dump()});
  {
    ScopedTimer t("outputs", timers);
    SaveVolume(out_dir / "labels.vdb", result.volume);
    if (options.write_meshes)
      summary["meshes"] = WriteMeshes(result.volume, out_dir / "meshes", options.write_interfaces);
    if (options.write_slices) {
      nlohmann::json slices = nlohmann::json::array();
      const std::vector<fs::path> written = WriteLabelSlices(result.volume, out_dir / "slices");
      for (const auto& p : written) slices.push_back(p.filename().string());
      RemoveStaleOutputs(out_dir / "slices", written, {".png"});
      summary["slices"] = slices;
    }
  }
  const auto counts = result.volume.CountVoxelsPerLabel();
  for (int l = 0; l < result.volume.num_labels(); ++l)
    summary["voxels_per_label"][result.volume.labels()[l].name] = counts[l];
  summary["timings_s"] = timers.Totals();
  summary["peak_memory_bytes"] = PeakResidentBytes();
  result.summary = summary;
  WriteTextFileAtomically(out_dir / "summary.json", summary.dump(2) + "\n");
  std::error_code ec;
  fs::remove(out_dir / "checkpoint.solver", ec);
  return result;
}

}  // namespace semrec
