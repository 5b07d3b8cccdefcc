#include "pipeline/photo_reconstruct.h"

#include <algorithm>
#include <chrono>
#include <system_error>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "engine/dataset/colmap_model.h"
#include "engine/dataset/load_dataset.h"
#include "engine/dataset/semrec_dataset.h"
#include "mvs/sfm/depth_roi.h"
#include "mvs/sfm/image_folder.h"
#include "mvs/sfm/posed_dataset.h"
#include "mvs/sfm/scene_frame.h"
#include "mvs/stereo/depth_maps.h"
#include "mvs/stereo/view_selection.h"
#include "pipeline/grid_choice.h"
#include "pipeline/photo_workspace.h"

namespace semrec {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

json Vec(const Eigen::Vector3d& v) { return json{v.x(), v.y(), v.z()}; }

json PosesSignature(const PhotoReconstructOptions& o, const PhotoWorkspace& ws) {
  if (!ws.model().empty()) return {{"model", ws.model().string()}};
  const ColmapOptions& c = o.colmap;
  return {{"camera_model", c.camera_model},         {"single_camera", c.single_camera},
          {"matcher", MatcherKindName(c.matcher)},  {"exhaustive_max_images", c.exhaustive_max_images},
          {"sequential_overlap", c.sequential_overlap}, {"max_image_size_px", c.max_image_size_px},
          {"max_num_features", c.max_num_features}, {"min_registered_images", c.min_registered_images},
          {"reproducible", c.reproducible},
          {"exact_matcher", c.reproducible ? c.exact_matcher.ToJson() : json(nullptr)}};
}

json RoiJson(const Eigen::AlignedBox3d& roi) {
  return roi.isEmpty() ? json(nullptr) : json{Vec(roi.min()), Vec(roi.max())};
}

json SceneSignature(const SceneFrameOptions& s) {
  json j = {{"up", s.up ? Vec(*s.up) : json(nullptr)},
            {"align_up", s.align_up},
            {"ground_max_tilt_deg", s.ground_max_tilt_deg},
            {"ground_inlier_share", s.ground_inlier_share},
            {"min_ground_support", s.min_ground_support},
            {"ransac_iterations", s.ransac_iterations},
            {"roi", RoiJson(s.roi)},
            {"roi_percentile", s.roi_percentile},
            {"roi_min_views", s.roi_min_views},
            {"roi_max_reach", s.roi_max_reach},
            {"roi_margin", s.roi_margin},
            {"scale_m_per_unit", s.scale_m_per_unit},
            {"camera_height_m", s.camera_height_m}};
  // The rule's version matters only when the rule gives the region.
  if (s.roi.isEmpty()) j["roi_rule"] = kRegionRuleVersion;
  return j;
}

// The options of SceneSignature that only move the region of interest.
constexpr const char* kRegionKeys[] = {"roi", "roi_percentile", "roi_margin", "roi_min_views", "roi_max_reach",
                                       "roi_rule"};

// True when two dataset signatures differ at most in the region's options:
// the poses, the frame and the images are then those of the workspace.
bool SameBesidesRegion(json stored, json now) {
  now = json::parse(now.dump());  // compare as stored text, as PhotoWorkspace::StageDone does
  for (json* j : {&stored, &now})
    if (j->is_object() && j->contains("scene") && (*j)["scene"].is_object())
      for (const char* key : kRegionKeys) (*j)["scene"].erase(key);
  return stored.dump() == now.dump();
}

// Only the region's options changed: the region is computed again from the
// workspace's aligned sparse points (as the scene frame computed it) and
// written into scene_frame.json, and into dataset.json's `roi` (where the
// depth maps bound the region when there are no points and `maps_complete`).
void UpdateRegion(const fs::path& dataset_dir, const SceneFrameOptions& scene, bool maps_complete) {
  const Dataset d = ReadSemrecDataset(dataset_dir);
  const fs::path frame_file = dataset_dir / "scene_frame.json";
  SceneFrame frame = ReadSceneFrame(frame_file);
  frame.roi = RegionOfInterest(d, Rigid3d(), scene, frame.ground_input.has_value() && scene.align_up);
  Eigen::AlignedBox3d roi = frame.roi;
  if (roi.isEmpty() && maps_complete) roi = RoiFromDepthMaps(d, scene.roi_percentile, scene.roi_margin);
  WriteSceneFrame(frame, frame_file);
  WriteSemrecDatasetRoi(dataset_dir, roi);
  if (roi.isEmpty()) {
    SEMREC_LOG_INFO("region of interest: none yet (no sparse points); the depth maps will give it");
  } else {
    SEMREC_LOG_INFO("only the region of interest changed: ({:.2f}, {:.2f}, {:.2f}) .. ({:.2f}, {:.2f}, {:.2f}); "
                    "poses and maps are kept", roi.min().x(), roi.min().y(), roi.min().z(), roi.max().x(),
                    roi.max().y(), roi.max().z());
  }
}

// The dataset as the stereo sees it: with scene_frame.json's region (from
// --roi or the sparse points; none without points), not the one the depth
// stage derives from its own maps, so that whether the maps depend on the
// region does not change with the order of runs.
Dataset StereoInput(const fs::path& dataset_dir) {
  Dataset d = ReadSemrecDataset(dataset_dir);
  d.roi = ReadSceneFrame(dataset_dir / "scene_frame.json").roi;
  return d;
}

json StereoSignature(const PlaneSweepOptions& s) {
  return {{"window_px", s.window_px},
          {"num_planes", s.num_planes},
          {"num_neighbors", s.num_neighbors},
          {"best_k", s.best_k},
          {"min_texture_std", s.min_texture_std},
          {"sweep", {s.sweep_fronto_parallel, s.sweep_ground}},
          {"depth_m", {s.min_depth_m, s.max_depth_m}},
          {"depth_percentiles", {s.depth_percentile_low, s.depth_percentile_high, s.depth_margin}},
          {"max_cost", s.max_cost},
          {"min_confidence", s.min_confidence},
          {"consistency", {s.min_consistent_views, s.consistency_rel_depth}},
          {"speckle", {s.speckle_max_px, s.speckle_rel_depth}}};
}

json ScoresSignature(const ScoreOptions& s) {
  return {{"model", s.model.string()},           {"from_labels", s.from_labels.string()},
          {"from_scores", s.from_scores.string()}, {"label_map", s.label_map.string()},
          {"label_confidence", s.label_confidence}, {"half_float", s.half_float}};
}

json FillSignature(const DepthFillOptions& f) {
  return {{"tile_px", f.tile_px},
          {"radius_px", f.radius_px},
          {"passes", f.passes},
          {"min_support", f.min_support},
          {"max_rel_residual", f.max_rel_residual},
          {"min_inlier_share", f.min_inlier_share},
          {"max_extrapolation", f.max_extrapolation},
          {"confidence_scale", f.confidence_scale}};
}

bool HasScoreSource(const ScoreOptions& s) {
  return !s.model.empty() || !s.from_labels.empty() || !s.from_scores.empty();
}

// Relative score sources made absolute (from the current folder).
void AbsoluteScoreSources(ScoreOptions* s) {
  for (fs::path* p : {&s->model, &s->from_labels, &s->from_scores, &s->label_map})
    if (!p->empty() && p->is_relative()) *p = fs::absolute(*p).lexically_normal();
}

// The files and folders the score options name must exist (IoError naming
// the option and the path). The network file itself is found through the
// description (model_dir, $SEMREC_SHARED_DATA) and checked where it is loaded.
void CheckScoreSourcesExist(const ScoreOptions& s) {
  const std::pair<const char*, const fs::path*> sources[] = {
      {"scores.model", &s.model}, {"scores.from_labels", &s.from_labels},
      {"scores.from_scores", &s.from_scores}, {"scores.label_map", &s.label_map}};
  std::error_code ec;
  for (const auto& [field, path] : sources)
    if (!path->empty() && !fs::exists(*path, ec))
      throw IoError(*path, fmt::format("{} does not exist (from the command line, or recorded in the workspace)", field));
}

// The score options as the scores stage runs them: sources (recorded ones
// too) resolved from this folder, and checked to exist (IoError).
ScoreOptions ResolvedScoreSources(ScoreOptions s) {
  AbsoluteScoreSources(&s);
  CheckScoreSourcesExist(s);
  return s;
}

// Before a stage that forgets the scores' record runs: the scores will run
// again, so their sources must exist, or the run fails before it has
// forgotten or redone anything.
void CheckScoresCanRun(const ScoreOptions& s) {
  if (HasScoreSource(s)) ResolvedScoreSources(s);
}

// The posed, undistorted views: COLMAP's SfM result, or the given model
// (undistorted through COLMAP when its cameras have distortion).
Dataset LoadPoses(const PhotoReconstructOptions& o, const PhotoWorkspace& ws) {
  if (ws.model().empty()) {
    ColmapOptions c = o.colmap;
    if (!c.cancel_flag) c.cancel_flag = o.cancel_flag;  // semrec's matcher stops on Ctrl-C too
    ColmapRunner colmap(ws.colmap_dir(), ws.images(), c);
    const fs::path undistorted = colmap.Run();
    return ReadColmapModel(undistorted / "sparse", undistorted / "images");
  }
  Dataset given = LoadDataset(ws.model());
  for (View& v : given.views) v.image_path = ws.images() / v.name;
  given.image_dir = ws.images();
  if (static_cast<int>(given.views.size()) < o.colmap.min_registered_images)
    throw ValueError(fmt::format("model {} has {} posed images; at least {} are needed", ws.model().string(),
                                 given.views.size(), o.colmap.min_registered_images));
  if (HasOnlyPinholeCameras(given)) return given;
  if (given.source_format.rfind("colmap", 0) != 0)
    throw ValueError(fmt::format("model {} ({}) has lens distortion, which only COLMAP models may have here",
                                 ws.model().string(), given.source_format));
  SEMREC_LOG_INFO("model {} has lens distortion: undistorting with COLMAP", ws.model().string());
  ColmapRunner colmap(ws.colmap_dir(), ws.images(), o.colmap);
  const fs::path model_dir = DetectColmapModel(ws.model()) ? ws.model() : given.source;
  const fs::path undistorted = colmap.Undistort(model_dir);
  return ReadColmapModel(undistorted / "sparse", undistorted / "images");
}

void RemoveMaps(const fs::path& dataset_dir) {
  for (MapKind kind : {MapKind::kDepth, MapKind::kConfidence, MapKind::kScores}) {
    std::error_code ec;
    fs::remove_all(dataset_dir / std::string(MapFolderName(kind)), ec);
  }
}

void CheckCancel(const std::atomic<bool>* flag, const char* stage) {
  if (flag && flag->load()) throw CancelledError(fmt::format("cancelled before stage '{}'", stage));
}

}  // namespace

double DepthSigmaInSceneUnits(double sigma_per_m2, const Dataset& dataset) {
  return dataset.scale_known ? sigma_per_m2 * dataset.scale_m_per_unit : 0.0;
}

void HoldWidthsInScene(const Dataset& dataset, std::int64_t reference_voxels, ReconstructOptions* fusion) {
  GridChoiceOptions reference = fusion->grid;
  reference.voxel_size_m = 0;
  reference.max_voxels = reference_voxels;
  const double f = ChooseGrid(dataset, reference).voxel_size_m / ChooseGrid(dataset, fusion->grid).voxel_size_m;
  DataTermOptions& d = fusion->dataterm;
  for (double* w : {&d.band_voxels, &d.class_offset_voxels, &d.class_depth_voxels, &d.class_label_depth_voxels,
                    &d.camera_free_radius_voxels, &d.tsdf_truncation_voxels})
    *w *= f;
  SEMREC_LOG_INFO("fusion: no depth noise model: the data term's widths are those of a {}-voxel grid ({:.2f} x "
                  "this grid's voxels: band {:.2f}, class layer {:.2f} + {:.2f} voxels, labelled {:.2f})",
                  reference_voxels, f, d.band_voxels, d.class_offset_voxels, d.class_depth_voxels,
                  d.LabelledClassDepthVoxels());
}

bool PhotoReconstructOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  std::string sub;
  if (workspace.empty()) return fail("photo reconstruction needs a workspace folder (--out)");
  if (!colmap.Check(&sub)) return fail(sub);
  if (max_image_size_px != 0 && max_image_size_px < 64)
    return fail(fmt::format("max_image_size_px = {} must be 0 (keep) or >= 64", max_image_size_px));
  if (!scene.Check(&sub)) return fail(sub);
  if (!stereo.Check(&sub)) return fail("stereo: " + sub);
  if (!fill.Check(&sub)) return fail(sub);
  if (HasScoreSource(scores) && !scores.Check(&sub)) return fail("scores: " + sub);
  if (!fusion.Check(&sub)) return fail(sub);
  if (width_reference_voxels != 0 && width_reference_voxels < 1000)
    return fail(fmt::format("width_reference_voxels = {} must be 0 (off) or >= 1000 (a grid's voxel budget)",
                            width_reference_voxels));
  if (fusion.dataterm.kind == DataTermKind::kSemantic && !HasScoreSource(scores))
    return fail("the semantic data term needs class scores: give a network description (--network FILE.json) "
                "or imported labels / scores, or choose --dataterm tsdf or tvflux");
  return true;
}

bool IsPhotoWorkspace(const fs::path& path) { return PhotoWorkspace::IsWorkspace(path); }

ReconstructInput DetectReconstructInput(const fs::path& path) {
  if (PhotoWorkspace::IsWorkspace(path)) return ReconstructInput::kPhotoWorkspace;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return ReconstructInput::kDataset;
  for (const char* marker : {"dataset.json", "cameras.txt", "cameras.bin", "sparse", "gt_dense_cameras"})
    if (fs::exists(path / marker, ec)) return ReconstructInput::kDataset;
  for (const fs::directory_entry& e : fs::directory_iterator(path, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 8 && name.substr(name.size() - 8) == "_par.txt") return ReconstructInput::kDataset;
    if (e.path().extension() == ".camera") return ReconstructInput::kDataset;
  }
  for (const fs::directory_entry& e : fs::directory_iterator(path, ec))
    if (e.is_regular_file(ec) && IsImageFileName(e.path())) return ReconstructInput::kPhotoFolder;
  return ReconstructInput::kDataset;
}

PhotoReconstructResult ReconstructPhotos(const PhotoReconstructOptions& options) {
  PhotoReconstructOptions o = options;
  // The scores stage records its sources, and a later `semrec reconstruct WS`
  // from another folder reuses them: sources given now are made absolute, and
  // must exist before anything runs. Recorded ones are taken as recorded, so
  // that continuing a workspace whose sources an earlier version recorded
  // relative is not a change of options (and they need not exist while the
  // scores stage is not run again).
  o.scores = ResolvedScoreSources(o.scores);
  const bool existing = PhotoWorkspace::IsWorkspace(o.workspace);
  if (existing && !HasScoreSource(o.scores)) {
    // Continuing without naming the scores again: keep the ones it was made
    // with (a label map given now replaces the recorded one).
    const json stages = PhotoWorkspace::Open(o.workspace).Stages();
    if (stages.contains("scores")) {
      const json& sig = stages["scores"]["signature"];
      o.scores.model = sig.value("model", "");
      o.scores.from_labels = sig.value("from_labels", "");
      o.scores.from_scores = sig.value("from_scores", "");
      if (o.scores.label_map.empty()) o.scores.label_map = sig.value("label_map", "");
      o.scores.label_confidence = sig.value("label_confidence", o.scores.label_confidence);
      o.scores.half_float = sig.value("half_float", o.scores.half_float);
    }
  }
  std::string why;
  if (!o.Check(&why)) throw ValueError(why);
  fs::path images = o.images;
  if (images.empty() && !existing && !o.model.empty()) images = LoadDataset(o.model).image_dir;
  if (images.empty() && !existing)
    throw ValueError(fmt::format("{} is not a photo workspace, and no image folder was given", o.workspace.string()));

  // Inputs are checked before anything is written, so a bad folder leaves no workspace behind.
  const bool poses_needed = !existing || !PhotoWorkspace::Open(o.workspace).Stages().contains("dataset");
  if (poses_needed) {
    const fs::path folder = images.empty() ? PhotoWorkspace::Open(o.workspace).images() : images;
    const std::vector<fs::path> photos = ListImages(folder);
    CheckImagesReadable(photos);
    if (o.model.empty() && static_cast<int>(photos.size()) < o.colmap.min_registered_images)
      throw ValueError(fmt::format("{} holds {} images; structure from motion needs at least {}", folder.string(),
                                   photos.size(), o.colmap.min_registered_images));
  }
  PhotoWorkspace ws = images.empty() ? PhotoWorkspace::Open(o.workspace)
                                     : PhotoWorkspace::Create(o.workspace, images, o.model);
  SEMREC_LOG_INFO("photo workspace {} (images {}{})", ws.root().string(), ws.images().string(),
                  ws.model().empty() ? ", poses by COLMAP" : ", poses from " + ws.model().string());
  PhotoReconstructResult result;
  result.workspace = ws.root();
  json& seconds = result.stage_seconds;

  // poses + dataset: the posed views only matter for writing the dataset folder.
  const json poses_sig = PosesSignature(o, ws);
  const json dataset_sig = {
      {"poses", poses_sig}, {"scene", SceneSignature(o.scene)}, {"max_image_size_px", o.max_image_size_px}};
  const json stages_before = ws.Stages();
  const json stored_dataset_sig =
      stages_before.contains("dataset") ? stages_before["dataset"].value("signature", json()) : json();
  // Only the region's options differ (StageDone below would log the
  // difference as a full rerun, so the exact match is checked here first).
  const bool region_only = IsSemrecDataset(ws.dataset_dir()) && stages_before.contains("dataset") &&
                           stored_dataset_sig.dump() != json::parse(dataset_sig.dump()).dump() &&
                           SameBesidesRegion(stored_dataset_sig, dataset_sig);
  if (!region_only && ws.StageDone("dataset", dataset_sig) && IsSemrecDataset(ws.dataset_dir())) {
    seconds["poses"] = seconds["dataset"] = "cached";
  } else if (region_only) {
    // --roi and its percentiles only bound the grid (and the depth range of
    // views with few points, which the depth stage's signature then holds).
    CheckCancel(o.cancel_flag, "dataset");
    // Recorded as pending first: a run that stops before the end leaves a
    // signature that no options give, so the next one updates the region again.
    json pending = dataset_sig;
    for (const char* key : kRegionKeys) pending["scene"][key] = "pending";
    ws.MarkStageDone("dataset", pending, 0.0);
    ws.ForgetFrom("fusion");
    std::error_code ec;
    fs::remove(ws.model_dir() / "checkpoint.solver", ec);  // the solver's state on the old grid
    const auto start = std::chrono::steady_clock::now();
    const bool depth_done = ws.Stages().contains("depth");
    // Maps an interrupted stereo run left were made with the old region
    // where a view's depth range came from it: they go (before the new
    // region is recorded, so that no run can keep them).
    if (!depth_done && DepthRangesUseRoi(StereoInput(ws.dataset_dir()), o.stereo))
      for (MapKind kind : {MapKind::kDepth, MapKind::kConfidence})
        fs::remove_all(ws.dataset_dir() / std::string(MapFolderName(kind)), ec);
    UpdateRegion(ws.dataset_dir(), o.scene, depth_done);
    seconds["poses"] = "cached";
    seconds["dataset"] = Since(start);
    ws.MarkStageDone("dataset", dataset_sig, seconds["dataset"].get<double>());
  } else {
    CheckCancel(o.cancel_flag, "poses");
    CheckScoresCanRun(o.scores);
    ws.ForgetFrom("poses");
    auto start = std::chrono::steady_clock::now();
    Dataset posed = LoadPoses(o, ws);
    seconds["poses"] = Since(start);
    ws.MarkStageDone("poses", poses_sig, seconds["poses"].get<double>());
    start = std::chrono::steady_clock::now();
    RemoveMaps(ws.dataset_dir());  // maps of other poses are stale
    WritePosedDataset(std::move(posed), ws.dataset_dir(), o.scene, o.max_image_size_px);
    seconds["dataset"] = Since(start);
    ws.MarkStageDone("dataset", dataset_sig, seconds["dataset"].get<double>());
  }

  // The depth maps depend on the region only where a view's depth range
  // comes from it; the signature then holds the region.
  Dataset stereo_input = StereoInput(ws.dataset_dir());
  json depth_sig = StereoSignature(o.stereo);
  if (DepthRangesUseRoi(stereo_input, o.stereo)) depth_sig["roi"] = RoiJson(stereo_input.roi);
  if (ws.StageDone("depth", depth_sig)) {
    seconds["depth"] = "cached";
  } else {
    CheckCancel(o.cancel_flag, "depth");
    CheckScoresCanRun(o.scores);
    const bool changed = ws.Stages().contains("depth");
    ws.ForgetFrom("depth");
    PlaneSweepOptions stereo = o.stereo;
    stereo.overwrite = stereo.overwrite || changed;
    const auto start = std::chrono::steady_clock::now();
    // ComputeDepthMaps reports its own progress; the callback only relays Ctrl-C.
    const DepthMapsSummary s = ComputeDepthMaps(stereo_input, ws.dataset_dir(), stereo,
                                                [&](int, int) { return !(o.cancel_flag && o.cancel_flag->load()); });
    SEMREC_LOG_INFO("depth maps: {} computed, {} kept, {} views without neighbours, {:.1f}% pixels with depth",
                    s.computed, s.skipped, s.without_neighbors,
                    s.total_px > 0 ? 100.0 * static_cast<double>(s.valid_px) / static_cast<double>(s.total_px) : 0.0);
    Dataset with_depth = ReadSemrecDataset(ws.dataset_dir());
    if (stereo_input.roi.isEmpty()) {
      // No sparse points (given calibrations): the depth maps bound the scene
      // (these maps: a region from earlier maps is replaced).
      with_depth.roi = RoiFromDepthMaps(with_depth, o.scene.roi_percentile, o.scene.roi_margin);
      if (with_depth.roi.isEmpty())
        throw ValueError(fmt::format("no view of {} got a depth map; nothing bounds the scene (give --roi)",
                                     ws.dataset_dir().string()));
      SEMREC_LOG_INFO("region of interest from the depth maps: ({:.2f}, {:.2f}, {:.2f}) .. ({:.2f}, {:.2f}, {:.2f})",
                      with_depth.roi.min().x(), with_depth.roi.min().y(), with_depth.roi.min().z(),
                      with_depth.roi.max().x(), with_depth.roi.max().y(), with_depth.roi.max().z());
      WriteSemrecDatasetRoi(ws.dataset_dir(), with_depth.roi);
    }
    seconds["depth"] = Since(start);
    ws.MarkStageDone("depth", depth_sig, seconds["depth"].get<double>());
  }

  const json scores_sig = ScoresSignature(o.scores);
  if (!HasScoreSource(o.scores)) {
    seconds["scores"] = "none";
  } else if (ws.StageDone("scores", scores_sig)) {
    seconds["scores"] = "cached";
  } else {
    CheckCancel(o.cancel_flag, "scores");
    // A recorded source that is no longer there fails before the stage's
    // records are forgotten. Recorded relative ones are resolved from this
    // folder now, and recorded absolute.
    ScoreOptions scores = ResolvedScoreSources(o.scores);
    const json run_sig = ScoresSignature(scores);
    const bool changed = ws.Stages().contains("scores");
    ws.ForgetFrom("scores");
    scores.overwrite = scores.overwrite || changed;
    const auto start = std::chrono::steady_clock::now();
    const Dataset d = ReadSemrecDataset(ws.dataset_dir());
    Progress progress("class scores", d.views.size());
    const ScoreSummary s = ComputeScoreMaps(d, ws.dataset_dir(), scores, &progress);
    progress.Finish();
    SEMREC_LOG_INFO("class scores: {} computed, {} kept ({})", s.computed, s.skipped,
                    s.network.empty() ? "imported" : s.network.string());
    seconds["scores"] = Since(start);
    ws.MarkStageDone("scores", run_sig, seconds["scores"].get<double>());
  }

  // The dataset as depth and scores left it; the fill writes only WS/filled.
  result.dataset = ReadSemrecDataset(ws.dataset_dir());

  // fill: into WS/filled, so the stereo maps stay as they were measured.
  const bool fill = o.fill.enabled && HasScoreSource(o.scores);
  const fs::path filled_dir = ws.filled_dir();
  if (!fill) {
    seconds["fill"] = "off";
    if (ws.Stages().contains("fill")) ws.ForgetFrom("fill");  // the fused model was made from filled maps
    std::error_code ec;
    fs::remove_all(filled_dir, ec);  // also what a cancelled fill left
  } else if (const json fill_sig = FillSignature(o.fill); ws.StageDone("fill", fill_sig)) {
    seconds["fill"] = "cached";
  } else {
    CheckCancel(o.cancel_flag, "fill");
    ws.ForgetFrom("fill");
    std::error_code ec;
    fs::remove_all(filled_dir, ec);  // maps of other depths, scores or options are stale
    const auto start = std::chrono::steady_clock::now();
    Progress progress("depth fill", result.dataset.views.size());
    const DepthFillStats s = FillDepthMaps(result.dataset, filled_dir, o.fill, &progress, o.cancel_flag);
    progress.Finish();
    const double px = std::max<double>(1.0, static_cast<double>(s.pixels));
    SEMREC_LOG_INFO("depth fill: {:.1f}% of the pixels measured, {:.1f}% filled ({} of {} holes of occupied "
                    "classes)", 100.0 * s.measured / px, 100.0 * s.filled / px, s.filled, s.holes);
    seconds["fill"] = Since(start);
    ws.MarkStageDone("fill", fill_sig, seconds["fill"].get<double>());
  }

  ReconstructOptions fusion_options = o.fusion;
  if (!o.depth_sigma_in_scene_units && fusion_options.dataterm.depth_sigma_per_m2 > 0) {
    if (!result.dataset.scale_known)
      SEMREC_LOG_INFO("fusion: the scale of the poses is unknown: depth noise model off, band in voxels "
                      "(--depth-sigma applies one in the scene's units)");
    // The field holds the coefficient in the scene's units from here on.
    fusion_options.dataterm.depth_sigma_per_m2 =
        DepthSigmaInSceneUnits(fusion_options.dataterm.depth_sigma_per_m2, result.dataset);
  }
  if (fusion_options.dataterm.depth_sigma_per_m2 == 0 && o.width_reference_voxels > 0)
    HoldWidthsInScene(result.dataset, o.width_reference_voxels, &fusion_options);
  // A rerun with another evidence budget, checkpoint interval or --resume
  // finds the fused model it already has.
  json fusion_sig = fusion_options.ResultSignature();
  const fs::path summary_file = ws.model_dir() / "summary.json";
  if (ws.StageDone("fusion", fusion_sig) && fs::exists(summary_file)) {
    seconds["fusion"] = "cached";
  } else {
    CheckCancel(o.cancel_flag, "fusion");
    ws.ForgetFrom("fusion");
    ReconstructOptions fusion = fusion_options;
    // Resume the solver only from a checkpoint made with these very options.
    const fs::path started = ws.model_dir() / "fusion_options.json";
    const fs::path checkpoint = ws.model_dir() / "checkpoint.solver";
    const bool same = fs::exists(started) && ReadFileToString(started) == fusion_sig.dump() + "\n";
    std::error_code ec;
    if (!same) fs::remove(checkpoint, ec);
    fusion.resume = fusion.resume || (same && fs::exists(checkpoint));
    WriteTextFileAtomically(started, fusion_sig.dump() + "\n");
    fusion.cancel_flag = o.cancel_flag;
    const auto start = std::chrono::steady_clock::now();
    // Views stereo could not match (no neighbour) carry no evidence: fuse the others.
    Dataset fused = result.dataset;
    std::erase_if(fused.views, [](const View& v) { return v.depth_path.empty(); });
    if (fill) {
      for (View& v : fused.views) {
        const fs::path depth = SemrecMapPath(filled_dir, MapKind::kDepth, v.name);
        if (!fs::exists(depth)) continue;  // a view without scores: its measured maps
        v.depth_path = depth;
        v.confidence_path = SemrecMapPath(filled_dir, MapKind::kConfidence, v.name);
      }
    }
    if (fused.views.size() < result.dataset.views.size())
      SEMREC_LOG_WARN("fusion: {} of {} views have no depth map and are left out",
                      result.dataset.views.size() - fused.views.size(), result.dataset.views.size());
    if (fused.views.empty())
      throw ValueError(fmt::format("no view of {} has a depth map: nothing to fuse", ws.dataset_dir().string()));
    Reconstruct(fused, ws.model_dir(), fusion);
    seconds["fusion"] = Since(start);
    ws.MarkStageDone("fusion", fusion_sig, seconds["fusion"].get<double>());
  }
  result.summary = json::parse(ReadFileToString(summary_file), nullptr, /*allow_exceptions=*/false);
  SEMREC_LOG_INFO("photo reconstruction stages: {}", seconds.dump());
  return result;
}

}  // namespace semrec
