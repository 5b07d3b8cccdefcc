#include "pipeline/photo_reconstruct.h"

#include <gtest/gtest.h>

#include <cmath>

#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/colmap_model.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/label_png_io.h"
#include "engine/image/map_io.h"
#include "engine/synth/synth.h"
#include "mvs/sfm/scene_frame.h"
#include "pipeline/photo_workspace.h"
#include "tests/mvs/sfm/fake_colmap.h"
#include "tests/mvs/stereo/textured_plane.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

// `n` small decodable grey PNGs.
void WritePhotos(const fs::path& dir, int n) {
  for (int i = 0; i < n; ++i) {
    LabelImage img(32, 24);
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 32; ++x) img.at(x, y) = static_cast<std::uint16_t>((x * 7 + y * 13 + i * 5) % 256);
    WriteLabelPng(dir / fmt::format("frame_{:03d}.png", i), img, LabelPngBits::k8);
  }
}

PhotoReconstructOptions Options(const fs::path& images, const fs::path& ws, const fs::path& colmap) {
  PhotoReconstructOptions o;
  o.images = images;
  o.workspace = ws;
  o.colmap.colmap_path = colmap.string();
  o.colmap.num_threads = 1;
  o.fusion.dataterm.kind = DataTermKind::kTsdf;  // no scores needed
  return o;
}

TEST(PhotoReconstruct, FolderWithoutImagesFailsBeforeWritingAnything) {
  testing::ScratchDir dir;
  testing::WriteBytes(dir / "photos" / "notes.txt", "no photos");
  try {
    ReconstructPhotos(Options(dir / "photos", dir / "ws", "colmap"));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("photos"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no image file"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "ws"));
}

TEST(PhotoReconstruct, UnreadableImagesAreNamed) {
  testing::ScratchDir dir;
  WritePhotos(dir / "photos", 3);
  testing::WriteBytes(dir / "photos" / "frame_001.png", "\x89PNG\r\n\x1a\n truncated");
  testing::WriteBytes(dir / "photos" / "frame_002.png", "");
  try {
    ReconstructPhotos(Options(dir / "photos", dir / "ws", "colmap"));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("frame_001.png"), std::string::npos) << what;
    EXPECT_NE(what.find("1 more of the 3 images"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir / "ws" / "workspace.json"));
}

TEST(PhotoReconstruct, TooFewPhotosForSfmAreRejected) {
  testing::ScratchDir dir;
  WritePhotos(dir / "photos", 2);
  EXPECT_THROW(ReconstructPhotos(Options(dir / "photos", dir / "ws", "colmap")), ValueError);
}

TEST(PhotoReconstruct, ColmapFailureNamesTheStepAndLeavesAResumableWorkspace) {
  testing::ScratchDir dir;
  WritePhotos(dir / "photos", 4);
  const auto fake = testing::WriteFakeColmap(dir.path(), "matches_importer",
                                             "ERROR: Check failed: matcher ran out of memory");
  try {
    ReconstructPhotos(Options(dir / "photos", dir / "ws", fake.script));
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'matcher'"), std::string::npos) << what;
    EXPECT_NE(what.find("matcher ran out of memory"), std::string::npos) << what;
  }
  const PhotoWorkspace ws = PhotoWorkspace::Open(dir / "ws");
  EXPECT_EQ(ws.images(), fs::weakly_canonical(dir / "photos"));
  EXPECT_TRUE(ws.Stages().empty());  // no stage finished
  const auto steps = nlohmann::json::parse(ReadFileToString(dir / "ws" / "colmap" / "steps.json"));
  EXPECT_TRUE(steps.contains("feature_extractor"));
  EXPECT_FALSE(steps.contains("matcher"));
}

TEST(PhotoReconstruct, TooFewRegisteredImagesFailClearly) {
  testing::ScratchDir dir;
  WritePhotos(dir / "photos", 5);
  const auto fake = testing::WriteFakeColmap(dir.path());
  Dataset d;  // the fake mapper registers two of the five
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 32, 24, {30, 30, 16, 12});
  for (int i = 0; i < 2; ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = fmt::format("frame_{:03d}.png", i);
    v.camera_id = 1;
    d.views.push_back(v);
  }
  WriteColmapModel(d, fake.model, ColmapModelFormat::kText);
  try {
    ReconstructPhotos(Options(dir / "photos", dir / "ws", fake.script));
    FAIL() << "expected Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("registered only 2 of the 5 images"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(PhotoWorkspace::Open(dir / "ws").Stages().contains("poses"));
  // Reopening the workspace with other photos is refused, naming both.
  WritePhotos(dir / "other", 3);
  try {
    ReconstructPhotos(Options(dir / "other", dir / "ws", fake.script));
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("other"), std::string::npos) << e.what();
  }
}

// Pixels with a depth, over every map of `dir`/depth.
std::int64_t PixelsWithDepth(const Dataset& d, const fs::path& root) {
  std::int64_t n = 0;
  for (const View& v : d.views) {
    const fs::path p = SemrecMapPath(root, MapKind::kDepth, v.name);
    if (!fs::exists(p)) continue;
    for (float z : ReadDepthMap(p).data) n += z > 0 ? 1 : 0;
  }
  return n;
}

// Given poses without sparse points (four views of a textured plane, a
// semrec dataset in dir/planes, every pixel labelled "building" in
// dir/labels) and options that run stereo, imported labels as scores, the
// fill and a quick semantic fusion; no COLMAP needed.
PhotoReconstructOptions PlaneViewsOptions(const fs::path& dir) {
  const fs::path given = dir / "planes";
  using testing::PoseAt;
  using testing::TestCamera;
  using testing::TexturedPlane;
  const TexturedPlane plane = TexturedPlane::Make({0.1, 0, 1}, {0, 0, 5}, 21);
  Dataset d;
  d.cameras[1] = TestCamera(160, 120);
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, 3), Eigen::Vector3d(4, 4, 8));
  d.image_dir = given / "images";
  d.scale_known = true;
  fs::create_directories(d.image_dir);
  fs::create_directories(dir / "labels");
  const std::vector<double> xs = {0.0, 0.4, -0.4, 0.8};
  for (size_t i = 0; i < xs.size(); ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.camera_id = 1;
    v.name = fmt::format("v{}.png", i);
    v.cam_from_world = PoseAt({xs[i], 0, 0});
    const StereoView sv = plane.Render(d.cameras[1], v.cam_from_world, nullptr);
    LabelImage grey(160, 120), labels(160, 120, 2);  // every pixel "building"
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x)
        grey.at(x, y) = static_cast<std::uint16_t>(std::lround(255 * sv.grey.at(x, y)));
    WriteLabelPng(d.image_dir / v.name, grey, LabelPngBits::k8);
    WriteLabelPng(dir / "labels" / v.name, labels, LabelPngBits::k8);
    d.views.push_back(v);
  }
  WriteSemrecDataset(d, given);

  PhotoReconstructOptions o;
  o.model = given;
  o.workspace = dir / "ws";
  o.stereo.num_planes = 32;
  o.stereo.best_k = 1;
  o.scores.from_labels = dir / "labels";
  o.stereo.min_depth_m = 3;  // the plane lies at z = 4.5..5.5 in every view
  o.stereo.max_depth_m = 8;
  o.fusion.dataterm.kind = DataTermKind::kSemantic;
  o.fusion.grid.voxel_size_m = 0.5;
  o.fusion.solver.max_iterations = 30;
  o.fusion.checkpoint_interval = 0;
  o.fusion.write_meshes = false;
  o.fusion.write_slices = false;
  return o;
}

TEST(PhotoReconstruct, FillStageRunsBeforeTheFusionAndOffFusesAgain) {
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  const PhotoReconstructResult first = ReconstructPhotos(o);
  ASSERT_TRUE(first.stage_seconds["fill"].is_number()) << first.stage_seconds.dump();
  const Dataset ws_dataset = ReadSemrecDataset(dir / "ws" / "dataset");
  const std::int64_t measured = PixelsWithDepth(ws_dataset, dir / "ws" / "dataset");
  const std::int64_t filled = PixelsWithDepth(ws_dataset, dir / "ws" / "filled");
  EXPECT_GT(measured, 0);
  EXPECT_GT(filled, measured);  // the stereo holes on walls and ground got depths
  const nlohmann::json stages = PhotoWorkspace::Open(o.workspace).Stages();
  EXPECT_TRUE(stages.contains("fill"));

  o.fill.enabled = false;  // the model was fused from filled maps: fuse again
  const PhotoReconstructResult off = ReconstructPhotos(o);
  EXPECT_EQ(off.stage_seconds["fill"], "off");
  EXPECT_TRUE(off.stage_seconds["fusion"].is_number()) << off.stage_seconds.dump();
  EXPECT_EQ(off.stage_seconds["depth"], "cached");
  EXPECT_FALSE(fs::exists(dir / "ws" / "filled"));
  // What a cancelled fill leaves (maps, no stage record) goes too.
  fs::create_directories(dir / "ws" / "filled" / "depth");
  EXPECT_EQ(ReconstructPhotos(o).stage_seconds["fusion"], "cached");
  EXPECT_FALSE(fs::exists(dir / "ws" / "filled"));

  o.fill.enabled = true;
  o.fill.max_rel_residual = 0.05;  // other fill options: fill and fuse again
  const PhotoReconstructResult again = ReconstructPhotos(o);
  EXPECT_TRUE(again.stage_seconds["fill"].is_number());
  EXPECT_TRUE(again.stage_seconds["fusion"].is_number());
  EXPECT_EQ(ReconstructPhotos(o).stage_seconds["fill"], "cached");
}

// A new region of interest only moves the grid: depth, scores and fill are
// kept and the fusion runs again, unless a view's depth range (or a ground
// sweep's heights) came from the region: then its maps depend on it and the
// stereo runs again too.
TEST(PhotoReconstruct, ARegionChangeKeepsTheMapsAndFusesAgain) {
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  o.stereo.sweep_ground = false;  // with a manual depth range nothing of the stereo reads the region
  const fs::path dataset_dir = dir / "ws" / "dataset";
  const PhotoReconstructResult first = ReconstructPhotos(o);
  ASSERT_TRUE(first.stage_seconds["depth"].is_number()) << first.stage_seconds.dump();
  const Eigen::AlignedBox3d from_maps = ReadSemrecDataset(dataset_dir).roi;  // no points: the depth maps'
  ASSERT_FALSE(from_maps.isEmpty());

  const Eigen::AlignedBox3d small(Eigen::Vector3d(-1, -1, 4), Eigen::Vector3d(1, 1, 6));
  o.scene.roi = small;
  const PhotoReconstructResult moved = ReconstructPhotos(o);
  for (const char* stage : {"poses", "depth", "scores", "fill"})
    EXPECT_EQ(moved.stage_seconds[stage], "cached") << stage << ": " << moved.stage_seconds.dump();
  EXPECT_TRUE(moved.stage_seconds["dataset"].is_number()) << moved.stage_seconds.dump();
  EXPECT_TRUE(moved.stage_seconds["fusion"].is_number()) << moved.stage_seconds.dump();
  EXPECT_TRUE(ReadSemrecDataset(dataset_dir).roi.isApprox(small));
  EXPECT_TRUE(ReadSceneFrame(dataset_dir / "scene_frame.json").roi.isApprox(small));
  // The grid is the new region's: 2 x 2 x 2 m of 0.5 m voxels.
  const nlohmann::json grid = moved.summary["grid"];
  EXPECT_EQ(grid["dims"], nlohmann::json({4, 4, 4})) << moved.summary.dump();
  EXPECT_EQ(ReconstructPhotos(o).stage_seconds["fusion"], "cached");

  // An update that fails half-way is recorded as pending, so a rerun even
  // with the earlier options updates the region again.
  {
    const fs::path frame = dataset_dir / "scene_frame.json";
    const std::string good = ReadFileToString(frame);
    WriteTextFileAtomically(frame, "{");
    PhotoReconstructOptions other = o;
    other.scene.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-2, -2, 4), Eigen::Vector3d(2, 2, 6));
    EXPECT_THROW(ReconstructPhotos(other), FormatError);
    const nlohmann::json sig = PhotoWorkspace::Open(o.workspace).Stages()["dataset"]["signature"];
    EXPECT_EQ(sig["scene"]["roi"], "pending") << sig.dump();
    WriteTextFileAtomically(frame, good);
  }
  // A run that stopped in the middle of an update (its record says pending,
  // the files hold something else) updates the region again.
  {
    PhotoWorkspace ws = PhotoWorkspace::Open(o.workspace);
    nlohmann::json sig = ws.Stages()["dataset"]["signature"];
    for (const char* key : {"roi", "roi_percentile", "roi_margin"}) sig["scene"][key] = "pending";
    ws.MarkStageDone("dataset", sig, 0.0);
    WriteSemrecDatasetRoi(dataset_dir, Eigen::AlignedBox3d(Eigen::Vector3d(-3, -3, 3), Eigen::Vector3d(3, 3, 7)));
  }
  EXPECT_TRUE(ReconstructPhotos(o).stage_seconds["fusion"].is_number());
  EXPECT_TRUE(ReadSemrecDataset(dataset_dir).roi.isApprox(small));

  // A workspace of a version before roi_min_views and roi_max_reach: its
  // signature lacks them, which is no change besides the region.
  {
    PhotoWorkspace ws = PhotoWorkspace::Open(o.workspace);
    nlohmann::json sig = ws.Stages()["dataset"]["signature"];
    ASSERT_TRUE(sig["scene"].contains("roi_min_views")) << sig.dump();
    sig["scene"].erase("roi_min_views");
    sig["scene"].erase("roi_max_reach");
    ws.MarkStageDone("dataset", sig, 0.0);
    const PhotoReconstructResult older = ReconstructPhotos(o);
    EXPECT_EQ(older.stage_seconds["depth"], "cached") << older.stage_seconds.dump();
    EXPECT_TRUE(ReadSemrecDataset(dataset_dir).roi.isApprox(small));
    // A given region does not depend on the rule: no version in the signature.
    EXPECT_FALSE(ws.Stages()["dataset"]["signature"]["scene"].contains("roi_rule"));
  }

  o.scene.roi = Eigen::AlignedBox3d();  // back to the estimate: no points, so the depth maps' region again
  const PhotoReconstructResult back = ReconstructPhotos(o);
  EXPECT_EQ(back.stage_seconds["depth"], "cached") << back.stage_seconds.dump();
  const Eigen::AlignedBox3d again = ReadSemrecDataset(dataset_dir).roi;
  EXPECT_LT((again.min() - from_maps.min()).norm(), 1e-9);
  EXPECT_LT((again.max() - from_maps.max()).norm(), 1e-9);
  // An older version of the region rule alone: the region is computed
  // again and only the fusion runs again.
  {
    PhotoWorkspace ws = PhotoWorkspace::Open(o.workspace);
    nlohmann::json sig = ws.Stages()["dataset"]["signature"];
    ASSERT_EQ(sig["scene"]["roi_rule"], kRegionRuleVersion) << sig.dump();
    sig["scene"]["roi_rule"] = kRegionRuleVersion - 1;
    ws.MarkStageDone("dataset", sig, 0.0);
    const PhotoReconstructResult rule = ReconstructPhotos(o);
    EXPECT_EQ(rule.stage_seconds["depth"], "cached") << rule.stage_seconds.dump();
    EXPECT_TRUE(rule.stage_seconds["fusion"].is_number()) << rule.stage_seconds.dump();
  }

  // With the ground sweep on, a region given now bounds the sweep's heights
  // (the views see no sparse points), as it would in a fresh workspace.
  o.stereo.sweep_ground = true;
  ASSERT_TRUE(ReconstructPhotos(o).stage_seconds["depth"].is_number());  // other stereo options
  // No region yet when the stereo ran (the one from its maps does not count).
  EXPECT_FALSE(PhotoWorkspace::Open(o.workspace).Stages()["depth"]["signature"].contains("roi"));
  o.scene.roi = small;
  const PhotoReconstructResult heights = ReconstructPhotos(o);
  EXPECT_TRUE(heights.stage_seconds["depth"].is_number()) << heights.stage_seconds.dump();
  EXPECT_TRUE(PhotoWorkspace::Open(o.workspace).Stages()["depth"]["signature"].contains("roi"));
  EXPECT_EQ(ReconstructPhotos(o).stage_seconds["depth"], "cached");

  // Without a manual depth range the views sweep the region's depths.
  testing::ScratchDir dir2;
  PhotoReconstructOptions r = PlaneViewsOptions(dir2.path());
  r.stereo.min_depth_m = r.stereo.max_depth_m = 0;
  r.scene.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, 3), Eigen::Vector3d(4, 4, 8));
  ASSERT_TRUE(ReconstructPhotos(r).stage_seconds["depth"].is_number());
  EXPECT_EQ(ReconstructPhotos(r).stage_seconds["depth"], "cached");
  r.scene.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, 3.5), Eigen::Vector3d(4, 4, 7));
  const PhotoReconstructResult swept = ReconstructPhotos(r);
  EXPECT_EQ(swept.stage_seconds["poses"], "cached") << swept.stage_seconds.dump();
  EXPECT_TRUE(swept.stage_seconds["depth"].is_number()) << swept.stage_seconds.dump();
  EXPECT_EQ(ReconstructPhotos(r).stage_seconds["depth"], "cached");
}

// `semrec reconstruct WS` reuses the scores' sources it was made with; given
// relative to another folder they must still be found from anywhere.
TEST(PhotoReconstruct, RelativeScoreSourcesAreFoundFromAnotherFolder) {
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  o.scores.from_labels = "labels";
  PhotoReconstructResult first;
  {
    testing::InFolder in_scratch(dir.path());
    first = ReconstructPhotos(o);
  }
  EXPECT_TRUE(first.stage_seconds["scores"].is_number()) << first.stage_seconds.dump();
  fs::create_directories(dir / "elsewhere");
  PhotoReconstructOptions again = o;
  again.scores = ScoreOptions{};  // continuing without naming the scores
  again.stereo.num_planes = 24;   // the stereo runs again, and with it the scores stage
  PhotoReconstructResult second;
  {
    testing::InFolder elsewhere(dir / "elsewhere");
    EXPECT_NO_THROW(second = ReconstructPhotos(again));
  }
  EXPECT_TRUE(second.stage_seconds["fusion"].is_number()) << second.stage_seconds.dump();
  const nlohmann::json sig = PhotoWorkspace::Open(o.workspace).Stages()["scores"]["signature"];
  EXPECT_EQ(fs::path(sig["from_labels"].get<std::string>()), (dir / "labels").lexically_normal()) << sig.dump();
}

TEST(PhotoReconstruct, SourcesRecordedRelativeByAnEarlierVersionAreNoChange) {
  // Versions before 770b031 recorded the score sources as given, relative to
  // the folder of that run. Continuing such a workspace from another folder
  // without naming the scores keeps every stage.
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  o.scores.from_labels = dir / "labels";
  ReconstructPhotos(o);
  const fs::path stages_file = o.workspace / "stages.json";
  nlohmann::json stages = nlohmann::json::parse(ReadFileToString(stages_file));
  stages["scores"]["signature"]["from_labels"] = "labels";
  WriteTextFileAtomically(stages_file, stages.dump(2));
  fs::create_directories(dir / "elsewhere");
  PhotoReconstructOptions again = o;
  again.scores = ScoreOptions{};
  PhotoReconstructResult second;
  {
    testing::InFolder elsewhere(dir / "elsewhere");
    EXPECT_NO_THROW(second = ReconstructPhotos(again));
  }
  EXPECT_EQ(second.stage_seconds["scores"], "cached") << second.stage_seconds.dump();
  EXPECT_EQ(second.stage_seconds["fusion"], "cached") << second.stage_seconds.dump();
  // When the stage runs again (new depth maps), the relative source is taken
  // from the current folder and recorded absolute from then on.
  again.stereo.num_planes = 24;
  PhotoReconstructResult third;
  {
    testing::InFolder in_scratch(dir.path());
    EXPECT_NO_THROW(third = ReconstructPhotos(again));
  }
  EXPECT_TRUE(third.stage_seconds["scores"].is_number()) << third.stage_seconds.dump();
  const nlohmann::json sig = PhotoWorkspace::Open(o.workspace).Stages()["scores"]["signature"];
  EXPECT_EQ(fs::path(sig["from_labels"].get<std::string>()), (dir / "labels").lexically_normal()) << sig.dump();
}

TEST(PhotoReconstruct, AMissingScoreSourceFailsBeforeAnyStageIsForgotten) {
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  o.scores.from_labels = dir / "labels";
  ReconstructPhotos(o);
  const nlohmann::json before = PhotoWorkspace::Open(o.workspace).Stages();
  ASSERT_TRUE(before.contains("scores") && before.contains("fusion")) << before.dump();
  PhotoReconstructOptions again = o;
  again.scores.from_labels = dir / "no-such-labels";
  again.stereo.num_planes = 24;  // the depth maps would be made again first
  try {
    ReconstructPhotos(again);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-labels"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scores.from_labels"), std::string::npos) << e.what();
  }
  EXPECT_EQ(PhotoWorkspace::Open(o.workspace).Stages(), before);
}

TEST(PhotoReconstruct, AMissingRecordedSourceFailsBeforeTheDepthMapsAreRedone) {
  testing::ScratchDir dir;
  PhotoReconstructOptions o = PlaneViewsOptions(dir.path());
  fs::copy(dir / "labels", dir / "moved-labels", fs::copy_options::recursive);
  o.scores.from_labels = dir / "moved-labels";
  ReconstructPhotos(o);
  fs::remove_all(dir / "moved-labels");  // the recorded source is gone
  const nlohmann::json before = PhotoWorkspace::Open(o.workspace).Stages();
  PhotoReconstructOptions again = o;
  again.scores = ScoreOptions{};  // continuing with the recorded sources
  again.stereo.num_planes = 24;   // the depth maps would be made again first
  EXPECT_THROW(ReconstructPhotos(again), IoError);
  EXPECT_EQ(PhotoWorkspace::Open(o.workspace).Stages(), before);
  // A label map given alone is the user's, checked like any given source
  // (it was silently replaced by the recorded one).
  PhotoReconstructOptions map_only = o;
  map_only.scores = ScoreOptions{};
  map_only.scores.label_map = dir / "no-such-map.json";
  try {
    ReconstructPhotos(map_only);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("scores.label_map"), std::string::npos) << e.what();
  }
  EXPECT_EQ(PhotoWorkspace::Open(o.workspace).Stages(), before);
}

TEST(PhotoReconstruct, SemanticFusionWithoutScoresIsAnOptionError) {
  PhotoReconstructOptions o;
  o.images = "photos";
  o.workspace = "ws";
  std::string why;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("--network"), std::string::npos) << why;
}

TEST(PhotoReconstruct, TheDepthNoiseModelNeedsAKnownScale) {
  // The rule of PhotoReconstructOptions::depth_sigma_in_scene_units: a noise
  // model in metres is converted to the scene's units, or off without a scale.
  const double k = 0.0005;
  Dataset d;  // SfM poses: arbitrary units
  EXPECT_EQ(DepthSigmaInSceneUnits(k, d), 0.0);
  d.scale_known = true;  // metric cameras (Strecha, Middlebury, synthetic)
  EXPECT_EQ(DepthSigmaInSceneUnits(k, d), k);
  // 0.25 m per unit: a point 8 units (2 m) away has σ = k·(2 m)² = 4k m = 16k units.
  d.scale_m_per_unit = 0.25;
  EXPECT_NEAR(DepthSigmaInSceneUnits(k, d) * 8.0 * 8.0, 16.0 * k, 1e-15);
}

TEST(PhotoReconstruct, WithoutANoiseModelTheWidthsKeepTheirLengthOnAFinerGrid) {
  Dataset d;
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(8, 8, 5));
  ReconstructOptions fusion;  // 2 000 000 voxels, chosen size
  fusion.dataterm.class_offset_voxels = 1.0;  // the default is 0, which scales to 0
  HoldWidthsInScene(d, 500'000, &fusion);
  // Voxel edges go with the cube root of the voxel count: 4x the voxels, 4^(1/3) x the widths in them.
  const double f = std::cbrt(4.0);
  const DataTermOptions defaults;
  EXPECT_NEAR(fusion.dataterm.band_voxels, f * defaults.band_voxels, 0.02 * f * defaults.band_voxels);
  EXPECT_NEAR(fusion.dataterm.class_depth_voxels, f * defaults.class_depth_voxels, 0.02 * f * defaults.class_depth_voxels);
  EXPECT_NEAR(fusion.dataterm.class_label_depth_voxels, f * defaults.class_label_depth_voxels,
              0.02 * f * defaults.class_label_depth_voxels);
  EXPECT_NEAR(fusion.dataterm.class_offset_voxels, f * 1.0, 0.02 * f);
  EXPECT_NEAR(fusion.dataterm.camera_free_radius_voxels, f * defaults.camera_free_radius_voxels,
              0.02 * f * defaults.camera_free_radius_voxels);
  EXPECT_NEAR(fusion.dataterm.tsdf_truncation_voxels, f * defaults.tsdf_truncation_voxels,
              0.02 * f * defaults.tsdf_truncation_voxels);
  // A given voxel: the band of the 500 000-voxel grid (voxel (320 / 5e5)^(1/3) = 0.0862) in 0.5 voxels.
  ReconstructOptions coarse;
  coarse.grid.voxel_size_m = 0.5;
  HoldWidthsInScene(d, 500'000, &coarse);
  EXPECT_NEAR(coarse.dataterm.band_voxels * 0.5, defaults.band_voxels * std::cbrt(320.0 / 5e5), 0.02);
  // Check() refuses a budget too small to be a grid.
  PhotoReconstructOptions o;
  o.images = "photos";
  o.workspace = "ws";
  o.fusion.dataterm.kind = DataTermKind::kTsdf;
  o.width_reference_voxels = 10;
  std::string why;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("width_reference_voxels = 10"), std::string::npos) << why;
}

TEST(PhotoReconstruct, DetectsWhatItWasGiven) {
  testing::ScratchDir dir;
  WritePhotos(dir / "photos", 2);
  EXPECT_EQ(DetectReconstructInput(dir / "photos"), ReconstructInput::kPhotoFolder);
  testing::WriteBytes(dir / "posed" / "cameras.txt", "# a COLMAP model");
  testing::WriteBytes(dir / "posed" / "a.png", "x");
  EXPECT_EQ(DetectReconstructInput(dir / "posed"), ReconstructInput::kDataset);
  PhotoWorkspace::Create(dir / "ws", dir / "photos", "");
  EXPECT_EQ(DetectReconstructInput(dir / "ws"), ReconstructInput::kPhotoWorkspace);
  EXPECT_EQ(DetectReconstructInput(dir / "missing"), ReconstructInput::kDataset);
}

}  // namespace
}  // namespace semrec
