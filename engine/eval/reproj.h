// Reprojected mIoU: a labelled result volume rendered into the views of a
// dataset and compared with their label images (the protocol that compares a
// 3D model with a per-frame segmentation network; docs/evaluation.md).
// Each pixel centre's ray is traversed voxel by voxel (exact grid traversal,
// Amanatides & Woo): the first occupied voxel gives the label; a ray that
// leaves the grid through free voxels only is free / sky.
//
//   LabelImage l = RenderVolumeLabels(dense, spec, camera, cam_from_world);
//   ReprojOptions o;  o.views = "camvid_0016E5/colmap_sparse";
//   o.label_map = "camvid_labels.json";           // label-image ids -> semrec names
//   ReprojReport r = EvaluateReprojection(result_volume, o);   // r.miou, r.iou[c]
//   o.renders_dir = "renders";                    // also renders/<stem>.png per view
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/camera/camera.h"
#include "engine/camera/rigid3d.h"
#include "engine/image/image.h"
#include "engine/volume/labeled_volume.h"

namespace semrec {

// Labels of `dense` (spec.num_voxels() values, 0 = free) seen through each
// pixel centre (x + 0.5, y + 0.5) of the camera; 0 where the ray meets no
// occupied voxel. Rows in parallel; deterministic.
LabelImage RenderVolumeLabels(std::span<const std::int32_t> dense, const GridSpec& spec,
                              const Camera& camera, const Rigid3d& cam_from_world);

struct ReprojOptions {
  // The views: any dataset LoadDataset reads (semrec folder, COLMAP model, ...).
  std::filesystem::path views;
  // Folder of label images <image stem>.png. Empty: each view's own label map
  // (semrec datasets), else the first of <views>/labels, <views>/../labels.
  std::filesystem::path labels_dir;
  // Label set JSON (docs/formats.md) whose `external` list maps label-image
  // ids to its labels (matched to the result by name), to "sky" or "ignore".
  // Empty: the views dataset's own label set.
  std::filesystem::path label_map;
  // Evaluate every n-th view (>= 1).
  int view_stride = 1;
  // Maps the views' world into the result's (e.g. a photo workspace's z-up
  // frame, mvs ReadAlignedFromInput); unset = the same frame.
  std::optional<Rigid3d> result_from_views;
  // When set, each evaluated view's render is also written here under its
  // image name with the extension .png (as the label images are found), in
  // the result's label colours; empty = no pictures.
  std::filesystem::path renders_dir;
  bool Check(std::string* why) const;
};

struct ReprojReport {
  // Evaluated classes: "free" (sky / free space) first, then every label name
  // some label-image id maps to, in the order the external list first names them.
  std::vector<std::string> class_names;
  // confusion[g][r]: pixels with image class g and rendered class r; the last
  // column counts rendered labels outside class_names.
  std::vector<std::vector<std::int64_t>> confusion;
  // Per class; nullopt when neither the images nor the renders have it.
  std::vector<std::optional<double>> iou;
  double miou = 0;               // mean over classes with a non-empty union (free included)
  double pixel_accuracy = 0;     // share of evaluated pixels whose classes agree
  int num_views = 0;
  std::int64_t num_pixels = 0;   // evaluated pixels
  std::int64_t num_ignored = 0;  // pixels of ignored ids
  nlohmann::json ToJson() const;
};

// IoU per class, mean, accuracy from `confusion` (fills those fields).
void FinishReprojReport(ReprojReport* report);

// Loads the views and their label images and renders `result` into them.
// Throws IoError / FormatError naming the file (missing label image, size
// different from the camera, an id the mapping does not list) and ValueError
// for bad options or a dataset without views.
ReprojReport EvaluateReprojection(const LabeledVolume& result, const ReprojOptions& options);

}  // namespace semrec
