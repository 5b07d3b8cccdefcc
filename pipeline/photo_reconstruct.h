// From a folder of photos to a semantic 3D model: `semrec reconstruct IMAGES
// --out WS`. Stages, each cached in the workspace (pipeline/photo_workspace.h,
// docs/formats.md "Photo workspace") and resumed on the next run:
//   poses    COLMAP SfM (mvs/sfm/colmap_runner.h) or given poses (--model:
//            a COLMAP model or workspace, Middlebury *_par.txt, Strecha
//            .camera files), undistorted to PINHOLE
//   dataset  up direction, region of interest, the semrec dataset folder
//            (mvs/sfm/posed_dataset.h)
//   depth    plane-sweep depth + confidence maps (mvs/stereo/depth_maps.h)
//   scores   class scores from an ONNX network or imports (mvs/scores/score_maps.h)
//   fill     depth holes filled inside class segments (mvs/stereo/depth_fill.h)
//   fusion   data term, solve, meshes and slice previews (pipeline/reconstruct.h)
// A stage runs again when its options' signature changed (and then all later
// stages too); `semrec reconstruct WS` continues an existing workspace.
//
//   PhotoReconstructOptions o;
//   o.images = "photos";  o.workspace = "ws";
//   o.scores.model = "mvs/models/espnet_camvid_480x360.json";
//   PhotoReconstructResult r = ReconstructPhotos(o);    // ws/model/labels.vdb, meshes/, slices/
#pragma once

#include <atomic>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/dataset/dataset.h"
#include "mvs/scores/score_maps.h"
#include "mvs/sfm/colmap_runner.h"
#include "mvs/sfm/scene_frame.h"
#include "mvs/stereo/depth_fill.h"
#include "mvs/stereo/plane_sweep_options.h"
#include "pipeline/reconstruct.h"

namespace semrec {

struct PhotoReconstructOptions {
  // Folder of photos (ListImages). Empty when continuing an existing
  // workspace, or when `model` names its images folder.
  std::filesystem::path images;
  // The workspace folder (created when missing).
  std::filesystem::path workspace;
  // Given poses instead of SfM (anything LoadDataset reads); empty = run COLMAP.
  std::filesystem::path model;
  // COLMAP steps (SfM, and undistortion of a given distorted model).
  ColmapOptions colmap;
  // Up direction and region of interest.
  SceneFrameOptions scene;
  // Longer image side of the dataset's images in pixels: larger (undistorted)
  // photos are downscaled for stereo, scores and fusion (0 = keep the size).
  int max_image_size_px = 1600;
  // Plane-sweep stereo.
  PlaneSweepOptions stereo;
  // Class scores: scores.model (network description) or an import; may stay
  // empty only when the fusion data term needs no scores (tsdf, tvflux).
  ScoreOptions scores;
  // Depth fill inside class segments before the fusion (needs class scores;
  // skipped without them or when fill.enabled is false).
  DepthFillOptions fill;
  // The fusion (data term, prior, grid, solver, outputs).
  ReconstructOptions fusion;
  // The fusion's depth noise model σ(d) = fusion.dataterm.depth_sigma_per_m2 · d²
  // is in metres. false: it is converted to the scene's units when the
  // dataset's scale is known (Strecha or Middlebury cameras, or a scale from
  // the scene options or the camera height: DepthSigmaInSceneUnits); in SfM's
  // arbitrary units it would be in the wrong units, so the band and class
  // weights stay in voxels (σ = 0). true: apply it as given (the user's model
  // in the scene's own units; `--depth-sigma` sets this).
  bool depth_sigma_in_scene_units = false;
  // Without a depth noise model (σ = 0: unknown scale) the data term's widths
  // — band, class layer offset and depth, camera ball, TSDF truncation —
  // count voxels of a grid of this many voxels over the region, not of the
  // grid the fusion solves on: a finer grid must not thin them in the scene
  // (CamVid at 2 000 000 voxels: reproj_miou 0.709 with widths in its own
  // voxels, 0.751 held at 500 000's; docs/benchmarks.md). 0 = the fusion's
  // own voxels (>= 0).
  std::int64_t width_reference_voxels = 500'000;
  // Set to stop cleanly between views / solver iterations (CancelledError).
  const std::atomic<bool>* cancel_flag = nullptr;

  bool Check(std::string* why) const;
};

struct PhotoReconstructResult {
  std::filesystem::path workspace;
  Dataset dataset;              // the workspace's semrec dataset, with its maps
  nlohmann::json summary;       // the fused model's summary.json
  nlohmann::json stage_seconds;  // per stage: seconds this run, or "cached"
};

// True when `path` is a photo workspace (workspace.json).
bool IsPhotoWorkspace(const std::filesystem::path& path);

// What `semrec reconstruct PATH` was given: a photo workspace (workspace.json);
// a posed dataset (dataset.json, a COLMAP model or workspace, *_par.txt,
// Strecha cameras: the layouts LoadDataset reads); else a folder holding image
// files directly is a photo folder; anything else is left to LoadDataset.
enum class ReconstructInput { kPhotoWorkspace, kPhotoFolder, kDataset };
ReconstructInput DetectReconstructInput(const std::filesystem::path& path);

// Runs the stages that are not done yet. Continuing a workspace without a
// score source reuses the one its scores were made with. Throws ValueError for bad options or
// too few registered images, IoError for a folder without (readable) images,
// Error naming the COLMAP step and its message when COLMAP fails,
// CancelledError when cancelled. On any failure the finished stages stay
// recorded and the failed one is not: rerunning continues from it.
PhotoReconstructResult ReconstructPhotos(const PhotoReconstructOptions& options);

// PhotoReconstructOptions::width_reference_voxels: scales the data term's
// widths in voxels (band, class layer, camera ball, TSDF truncation) by the
// voxel of a `reference_voxels` grid over the dataset's region over the
// fusion grid's voxel (fusion->grid), so that they keep their length.
void HoldWidthsInScene(const Dataset& dataset, std::int64_t reference_voxels, ReconstructOptions* fusion);

// The depth noise coefficient of σ(d) = k·d² in the scene's units, for k in
// metres (DataTermOptions::depth_sigma_per_m2): with s metres per unit,
// σ = k·(s·d)² / s = (k·s)·d². 0 (no noise model) when the dataset's scale is
// unknown (Dataset::scale_known: SfM poses without a scale from the scene).
double DepthSigmaInSceneUnits(double sigma_per_m2, const Dataset& dataset);

}  // namespace semrec
