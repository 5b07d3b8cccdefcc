// `semrec reconstruct DATASET --out DIR`: depth maps + class scores → labelled
// volume, meshes, slices and a summary (pipeline/reconstruct.h). Ctrl-C stops
// the solve after writing a checkpoint; `--resume` continues from it.
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/command.h"
#include "engine/core/errors.h"
#include "engine/dataset/load_dataset.h"
#include "pipeline/photo_reconstruct.h"
#include "pipeline/reconstruct.h"

namespace semrec::app {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

struct ReconstructCommandOptions {
  std::string dataset;             // dataset folder
  std::string out;                 // output folder
  std::string dataterm = "semantic";
  std::vector<double> roi;         // xmin ymin zmin xmax ymax zmax (world units); empty = dataset's
  double max_memory_gb = 0;        // memory limit in GiB; 0 = 80% of physical memory
  std::string object_pose;         // x,y,z,yaw_deg[,scale] of --object-prior
  ReconstructOptions pipeline;
  // Photos (pipeline/photo_reconstruct.h): used when `dataset` is a folder of
  // images or a photo workspace.
  PhotoReconstructOptions photos;
  std::string matcher = "auto";
  std::vector<double> up;          // given up direction (3 numbers); empty = estimate
  std::vector<double> depth_range;  // stereo depth range in metres (2 numbers); empty = automatic
};

// `semrec reconstruct IMAGES --out WS` or `semrec reconstruct WS`.
void RunPhotoReconstruct(ReconstructCommandOptions& opts, bool continuing) {
  PhotoReconstructOptions& p = opts.photos;
  if (continuing) {
    if (!opts.out.empty() && opts.out != opts.dataset)
      throw ValueError(fmt::format("{} is a photo workspace: continue it without --out (got --out {})",
                                   opts.dataset, opts.out));
    p.workspace = opts.dataset;
  } else {
    if (opts.out.empty()) throw ValueError("reconstruct: --out WS is required for a folder of photos");
    p.images = opts.dataset;
    p.workspace = opts.out;
  }
  p.colmap.matcher = ParseMatcherKind(opts.matcher);
  if (!opts.up.empty()) {
    if (opts.up.size() != 3) throw ValueError(fmt::format("--up needs 3 numbers, got {}", opts.up.size()));
    p.scene.up = Eigen::Vector3d(opts.up[0], opts.up[1], opts.up[2]);
  }
  if (!opts.depth_range.empty()) {
    if (opts.depth_range.size() != 2)
      throw ValueError(fmt::format("--depth-range needs 2 numbers, got {}", opts.depth_range.size()));
    p.stereo.min_depth_m = opts.depth_range[0];
    p.stereo.max_depth_m = opts.depth_range[1];
  }
  if (!opts.pipeline.grid.roi.isEmpty()) p.scene.roi = opts.pipeline.grid.roi;  // in the aligned frame
  p.fusion = opts.pipeline;
  p.cancel_flag = &g_interrupted;
  auto previous = std::signal(SIGINT, OnInterrupt);
  PhotoReconstructResult result;
  try {
    result = ReconstructPhotos(p);
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);
  fmt::print("workspace {}: {} views; model in {}/model\n", result.workspace.string(), result.dataset.views.size(),
             result.workspace.string());
  for (const auto& [stage, secs] : result.stage_seconds.items())
    fmt::print("  {:<8} {}\n", stage, secs.is_number() ? fmt::format("{:.1f} s", secs.get<double>()) : secs.get<std::string>());
  if (result.summary.contains("voxels_per_label"))
    for (const auto& [name, count] : result.summary["voxels_per_label"].items())
      fmt::print("  {:<12} {:>10} voxels\n", name, count.get<long long>());
}

void RunReconstruct(ReconstructCommandOptions& opts) {
  opts.pipeline.dataterm.kind = ParseDataTermKind(opts.dataterm);
  if (!opts.roi.empty()) {
    if (opts.roi.size() != 6)
      throw ValueError(fmt::format("--roi needs 6 numbers (min xyz, max xyz), got {}",
                                   opts.roi.size()));
    opts.pipeline.grid.roi = Eigen::AlignedBox3d(Eigen::Vector3d(opts.roi[0], opts.roi[1], opts.roi[2]),
                                                 Eigen::Vector3d(opts.roi[3], opts.roi[4], opts.roi[5]));
  }
  if (!opts.object_pose.empty()) {
    if (opts.pipeline.object_prior.empty()) throw ValueError("--object-pose needs --object-prior");
    opts.pipeline.object_pose = ParseObjectPose(opts.object_pose);
  }
  if (!(opts.max_memory_gb >= 0))
    throw ValueError(fmt::format("--max-memory-gb = {} must be >= 0", opts.max_memory_gb));
  opts.pipeline.max_memory_bytes =
      static_cast<std::int64_t>(opts.max_memory_gb * 1024.0 * 1024.0 * 1024.0);
  const ReconstructInput input = DetectReconstructInput(opts.dataset);
  if (input != ReconstructInput::kDataset) {
    RunPhotoReconstruct(opts, input == ReconstructInput::kPhotoWorkspace);
    return;
  }
  if (opts.out.empty()) throw ValueError("reconstruct: --out is required");
  std::string why;
  if (!opts.pipeline.Check(&why)) throw ValueError(why);
  const Dataset dataset = LoadDataset(opts.dataset);
  opts.pipeline.cancel_flag = &g_interrupted;
  auto previous = std::signal(SIGINT, OnInterrupt);
  ReconstructResult result;
  try {
    result = Reconstruct(dataset, opts.out, opts.pipeline);
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);
  fmt::print("wrote {}/labels.vdb\n", opts.out);
  const auto& counts = result.summary["voxels_per_label"];
  for (const auto& [name, count] : counts.items()) fmt::print("  {:<12} {:>10} voxels\n", name, count.get<long long>());
  if (result.summary.contains("solver"))
    fmt::print("solver: {}\n", result.summary["solver"]["report"].get<std::string>());
}

}  // namespace

void AddReconstructCommand(CLI::App& app, Commands& commands) {
  auto opts = std::make_shared<ReconstructCommandOptions>();
  ReconstructOptions& p = opts->pipeline;
  CLI::App* sub = app.add_subcommand(
      "reconstruct", "Fuse depth maps and class scores of a dataset into a labelled volume");
  sub->add_option("dataset", opts->dataset,
                  "Dataset with depth maps (and class scores), a folder of photos, or a photo workspace to continue")
      ->required();
  sub->add_option("--out", opts->out, "Output folder (the workspace, for photos)");
  PhotoReconstructOptions& ph = opts->photos;
  sub->add_option("--model", ph.model, "Photos: given poses (COLMAP model, *_par.txt, Strecha cameras) instead of SfM");
  sub->add_option("--network", ph.scores.model, "Photos: network description JSON (mvs/models/*.json)");
  sub->add_option("--network-dir", ph.scores.model_dir, "Photos: folder of the ONNX file (default: SEMREC_MODELS, ...)");
  sub->add_option("--colmap", ph.colmap.colmap_path, "Photos: the COLMAP executable")->capture_default_str();
  sub->add_option("--matcher", opts->matcher, "Photos: auto, sequential or exhaustive")
      ->check(CLI::IsMember({"auto", "sequential", "exhaustive"}))
      ->capture_default_str();
  sub->add_option("--camera-model", ph.colmap.camera_model, "Photos: COLMAP camera model")->capture_default_str();
  sub->add_option("--colmap-threads", ph.colmap.num_threads,
                  "Photos: COLMAP threads (-1 = all; its mapper runs on one unless --fast-sfm)")
      ->capture_default_str();
  sub->add_flag("!--fast-sfm", ph.colmap.reproducible,
                "Photos: COLMAP's own matcher and a multi-threaded mapper (faster mapping; poses differ from run to run)");
  sub->add_option("--max-image-size", ph.colmap.max_image_size_px, "Photos: longest side for SIFT, pixels")
      ->capture_default_str();
  sub->add_option("--image-size", ph.max_image_size_px,
                  "Photos: longer side of the images stereo and fusion use (0 = full size)")
      ->capture_default_str();
  sub->add_option("--up", opts->up, "Photos: up direction x y z in the poses' frame (default: estimated)")
      ->expected(3);
  sub->add_option("--camera-height", ph.scene.camera_height_m,
                  "Photos: camera height above the ground in metres, sets the scale (0 = unknown)")
      ->capture_default_str();
  sub->add_option("--depth-range", opts->depth_range,
                  "Photos: stereo depth range MIN MAX in metres (default: from the sparse points)")
      ->expected(2);
  sub->add_option("--planes", ph.stereo.num_planes, "Photos: stereo planes per sweep direction")
      ->capture_default_str();
  sub->add_option("--neighbors", ph.stereo.num_neighbors, "Photos: stereo neighbour views")->capture_default_str();
  sub->add_flag("!--no-fill", ph.fill.enabled, "Photos: keep the stereo depth holes (no fill inside class segments)");
  sub->add_option("--fill-residual", ph.fill.max_rel_residual,
                  "Photos: largest relative depth error of a fill plane's support")
      ->capture_default_str();
  sub->add_option("--fill-passes", ph.fill.passes, "Photos: fill passes (tile and radius double each pass)")
      ->capture_default_str();
  sub->add_option("--fill-confidence", ph.fill.confidence_scale,
                  "Photos: a filled pixel's confidence relative to its support's")
      ->capture_default_str();
  sub->add_option("--dataterm", opts->dataterm, "tsdf, tvflux or semantic")
      ->check(CLI::IsMember({"tsdf", "tvflux", "semantic"}))
      ->capture_default_str();
  sub->add_option("--voxel-size", p.grid.voxel_size_m, "Voxel edge in metres (0 = from --max-voxels)")
      ->capture_default_str();
  sub->add_option("--max-voxels", p.grid.max_voxels, "Voxel budget when the size is automatic")
      ->capture_default_str();
  sub->add_option("--roi", opts->roi, "Region: xmin ymin zmin xmax ymax zmax")->expected(6);
  sub->add_option("--width-reference-voxels", ph.width_reference_voxels,
                  "Photos without a depth noise model: band and class-layer widths count voxels of a grid this "
                  "large over the region (0 = the fusion's own voxels)")
      ->capture_default_str();
  sub->add_option("--prior", p.prior, "isotropic, urban (hand-set) or a prior file (JSON)")
      ->capture_default_str();
  sub->add_option("--smoothness", p.smoothness, "Isotropic smoothness weight")->capture_default_str();
  sub->add_option("--band", p.dataterm.band_voxels, "Band half-width δ in voxels")
      ->capture_default_str();
  sub->add_option("--depth-sigma", p.dataterm.depth_sigma_per_m2,
                  "Depth noise sigma(d) = s * d^2, s in 1/m; the band follows it (photos with "
                  "unknown scale: off unless given, then in the scene's units)")
      ->capture_default_str()
      ->each([opts](const std::string&) { opts->photos.depth_sigma_in_scene_units = true; });
  sub->add_option("--band-sigmas", p.dataterm.band_sigmas, "Band half-width in units of sigma(d)")
      ->capture_default_str();
  sub->add_flag("!--no-tsdf-carving", p.dataterm.tsdf_space_carving,
                "TSDF: do not integrate the line of sight in front of the band as free");
  sub->add_flag("!--no-ground-below", p.ground_below_grid,
                "Semantic: do not treat the region below the grid as ground");
  sub->add_option("--class-weight", p.dataterm.class_weight, "Weight of the class costs")
      ->capture_default_str();
  sub->add_option("--sky-weight", p.dataterm.sky_weight, "Weight γ of the sky term")
      ->capture_default_str();
  sub->add_option("--class-offset", p.dataterm.class_offset_voxels,
                  "Least depth behind the measured surface where the class costs start, voxels")
      ->capture_default_str();
  sub->add_option("--class-offset-sigmas", p.dataterm.class_offset_sigmas,
                  "The same least depth in units of sigma(d)")
      ->capture_default_str();
  sub->add_flag("!--no-class-precision", p.dataterm.class_precision_weighting,
                "Do not weight class costs by 1 / (1 + sigma(d) / voxel)");
  sub->add_option("--band-spread", p.dataterm.band_spread,
                  "Spread each band over its width: beta * min(1, floor / half-width)^P, P in [0, 1] (0 = off)")
      ->capture_default_str();
  sub->add_option("--class-depth", p.dataterm.class_depth_voxels,
                  "Depth of the layer that receives the class costs, voxels")
      ->capture_default_str();
  sub->add_option("--class-label-depth", p.dataterm.class_label_depth_voxels,
                  "Part of that layer, from its start, where the labels' costs differ, voxels "
                  "(deeper: occupied vs free only)")
      ->capture_default_str();
  sub->add_option("--class-free-mix", p.dataterm.free_class_cost_mix,
                  "Class cost of free space between the best (0) and the mean (1) class cost")
      ->capture_default_str();
  sub->add_option("--free-space-weight", p.dataterm.free_space_weight,
                  "Reward of free space in front of the band, per view")
      ->capture_default_str();
  sub->add_option("--near-free", p.dataterm.near_free_fraction,
                  "Every ray is free space up to this fraction of its view's near depth "
                  "(its --near-free-percentile of measured depths); 0 = off")
      ->capture_default_str();
  sub->add_option("--near-free-percentile", p.dataterm.near_free_percentile,
                  "Percentile of a view's measured depths that is its near depth")
      ->capture_default_str();
  sub->add_option("--camera-free-radius", p.dataterm.camera_free_radius_voxels,
                  "Free space around each camera centre, radius in voxels (0 = off)")
      ->capture_default_str();
  sub->add_option("--camera-free-weight", p.dataterm.camera_free_weight,
                  "Weight of the free space at the cameras (clearance and centre), x beta per view")
      ->capture_default_str();
  sub->add_option("--evidence-budget", p.dataterm.evidence_budget_mib,
                  "MiB of per-pixel evidence loaded at once by the data term (views per batch; "
                  "the result does not depend on it)")
      ->capture_default_str();
  sub->add_option("--iterations", p.solver.max_iterations, "Solver iteration limit")
      ->capture_default_str();
  sub->add_option("--gap-tolerance", p.solver.gap_tolerance, "Relative primal-dual gap to stop at")
      ->capture_default_str();
  sub->add_option("--checkpoint-interval", p.checkpoint_interval,
                  "Iterations between checkpoints (0 = none)")
      ->capture_default_str();
  sub->add_flag("--resume", p.resume, "Continue from the checkpoint in --out");
  sub->add_option("--max-memory-gb", opts->max_memory_gb,
                  "Refuse grids whose estimated memory exceeds this (0 = 80% of RAM)")
      ->capture_default_str();
  sub->add_option("--object-prior", p.object_prior, "Object shape prior (.vdb from train-prior --object-meshes)");
  sub->add_option("--object-label", p.object_label, "Label the object prior is for (default: the prior's)");
  sub->add_option("--object-pose", opts->object_pose,
                  "Where the object prior's reference frame stands: x,y,z,yaw_deg[,scale] (default: estimated)");
  sub->add_option("--object-transitions", p.object_transitions,
                  "Labels whose transitions from the object use its prior (default: all others; free,ground)")
      ->delimiter(',');
  sub->add_option("--object-prior-scale", p.object_prior_scale, "Multiplier of the object prior's costs")
      ->capture_default_str();
  sub->add_flag("!--no-meshes", p.write_meshes, "Do not write meshes");
  sub->add_flag("!--no-slices", p.write_slices, "Do not write PNG slices");
  commands.Add(sub, [opts] { RunReconstruct(*opts); });
}

}  // namespace semrec::app
