// The whole reconstruction on small synthetic scenes, judged by the ground
// truth the renderer wrote (engine/eval), not by the reconstruction itself.
#include "pipeline/reconstruct.h"
#include "pipeline/memory_estimate.h"

#include <cmath>

#include <gtest/gtest.h>

#include <set>
#include <tbb/global_control.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/load_dataset.h"
#include "engine/eval/eval.h"
#include "engine/image/map_io.h"
#include "engine/synth/synth.h"
#include "engine/volume/volume_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

// One town block with a few cameras: small enough for a unit test.
SynthOptions SmallTown(const fs::path& out) {
  SynthOptions o;
  o.out_dir = out;
  o.voxel_size_m = 0.5;
  o.town.blocks_x = 1;
  o.town.blocks_y = 1;
  o.town.block_m = 20;
  o.town.trees_per_side = 1;
  o.town.clutter_per_side = 1;
  o.cameras.street_views = 6;
  o.cameras.orbit_views = 6;
  o.cameras.aerial_views = 2;
  o.cameras.width_px = 120;
  o.cameras.height_px = 90;
  return o;
}

ReconstructOptions FastOptions() {
  ReconstructOptions o;
  o.grid.voxel_size_m = 0.5;
  o.solver.max_iterations = 150;
  o.checkpoint_interval = 0;
  o.write_meshes = false;
  return o;
}

class ReconstructTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::ScratchDir();
    RunSynth(SmallTown(dir_->path() / "town"));
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path Town() { return dir_->path() / "town"; }
  static inline testing::ScratchDir* dir_ = nullptr;
};

TEST_F(ReconstructTest, SemanticReconstructionFindsEveryClass) {
  testing::ScratchDir out;
  ReconstructOptions options = FastOptions();
  options.prior = "urban";
  ReconstructResult r = Reconstruct(LoadDataset(Town()), out.path(), options);
  EvalOptions eval;
  eval.gt = Town();
  eval.result = out / "labels.vdb";
  EvalReport report = RunEval(eval);
  // Building and ground dominate the scene and are seen by many views; they
  // must come out clearly (IoU against the GT volume), and the geometry must
  // be right at two GT voxels.
  ASSERT_GE(report.volume.iou.size(), 3u);
  EXPECT_GT(report.volume.iou[1].value_or(0), 0.5) << "ground";
  EXPECT_GT(report.volume.iou[2].value_or(0), 0.5) << "building";
  EXPECT_GT(report.f_score, 0.4);
  for (const char* f : {"labels.vdb", "summary.json", "options.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "checkpoint.solver"));
  EXPECT_FALSE(fs::is_empty(out / "slices"));
  const auto summary = nlohmann::json::parse(ReadFileToString(out / "summary.json"));
  EXPECT_GT(summary["timings_s"]["solve"].get<double>(), 0);
  EXPECT_GT(summary["peak_memory_bytes"].get<double>(), 0);
}

TEST_F(ReconstructTest, ARerunLeavesNoSlicesOrMeshesOfTheEarlierRun) {
  testing::ScratchDir out;
  // What an earlier run into the same folder left: another grid's slices, a
  // mesh of another label set; and a file of the user's that is no output.
  testing::WriteBytes(out / "slices" / "horizontal_z0999.png", "old");
  testing::WriteBytes(out / "meshes" / "roof.ply", "old");  // no label 'roof' here
  testing::WriteBytes(out / "meshes" / "notes.txt", "the user's own");
  ReconstructOptions options = FastOptions();
  options.write_meshes = true;
  options.solver.max_iterations = 20;
  Reconstruct(LoadDataset(Town()), out.path(), options);
  const auto summary = nlohmann::json::parse(ReadFileToString(out / "summary.json"));
  std::set<std::string> slices, listed;
  for (const auto& e : fs::directory_iterator(out / "slices")) slices.insert(e.path().filename().string());
  for (const auto& name : summary["slices"]) listed.insert(name.get<std::string>());
  EXPECT_EQ(slices, listed);
  EXPECT_FALSE(listed.count("horizontal_z0999.png"));
  EXPECT_FALSE(fs::exists(out / "meshes" / "roof.ply"));
  EXPECT_TRUE(fs::exists(out / "meshes" / "notes.txt"));
  ASSERT_FALSE(summary["meshes"].empty());
  for (const auto& m : summary["meshes"]) EXPECT_TRUE(fs::exists(out / "meshes" / m["file"].get<std::string>()));
}

TEST_F(ReconstructTest, SameLabelsForAnyThreadCount) {
  ReconstructOptions options = FastOptions();
  options.solver.max_iterations = 40;
  options.write_slices = false;
  testing::ScratchDir a, b;
  std::vector<std::int32_t> one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = Reconstruct(LoadDataset(Town()), a.path(), options).volume.ToDenseLabels();
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = Reconstruct(LoadDataset(Town()), b.path(), options).volume.ToDenseLabels();
  }
  EXPECT_EQ(one, two);
}

TEST_F(ReconstructTest, TsdfAndTvFluxGiveTwoLabels) {
  for (DataTermKind kind : {DataTermKind::kTsdf, DataTermKind::kTvFlux}) {
    testing::ScratchDir out;
    ReconstructOptions options = FastOptions();
    options.dataterm.kind = kind;
    options.write_slices = false;
    ReconstructResult r = Reconstruct(LoadDataset(Town()), out.path(), options);
    EXPECT_EQ(r.volume.num_labels(), 2) << DataTermKindName(kind);
    const auto counts = r.volume.CountVoxelsPerLabel();
    EXPECT_GT(counts[1], 1000) << DataTermKindName(kind);
    EXPECT_EQ(LoadVolume(out / "labels.vdb").labels()[1].name, "occupied");
  }
}

TEST_F(ReconstructTest, BadInputsFailAndLeaveNoHalfWrittenOutputs) {
  // A copy of the dataset whose first depth map has the wrong size.
  testing::ScratchDir dir;
  fs::copy(Town(), dir / "town", fs::copy_options::recursive);
  Dataset dataset = LoadDataset(dir / "town");
  WriteDepthMap(dataset.views[0].depth_path, FloatImage(7, 5, {"Z"}, 1.0f));
  const fs::path out = dir / "out";
  try {
    Reconstruct(dataset, out, FastOptions());
    FAIL() << "accepted a depth map of the wrong size";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find(dataset.views[0].depth_path.filename().string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "labels.vdb"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  for (const auto& entry : fs::recursive_directory_iterator(dir.path()))
    EXPECT_FALSE(IsTemporaryOutputName(entry.path())) << entry.path();
  // A prior for another number of labels.
  ReconstructOptions options = FastOptions();
  options.prior = (dir / "p.json").string();
  WriteTextFileAtomically(options.prior,
                          R"({"format": "semrec.priors", "version": 1, "num_labels": 3,
                              "default": {"summands": [{"type": "ball", "radius": 1.0}]},
                              "transitions": []})");
  EXPECT_THROW(Reconstruct(LoadDataset(Town()), dir / "out2", options), ValueError);
  // Options that fail Check().
  options = FastOptions();
  options.smoothness = -1;
  EXPECT_THROW(Reconstruct(LoadDataset(Town()), dir / "out3", options), ValueError);
}

}  // namespace
}  // namespace semrec

namespace semrec {
namespace {

TEST_F(ReconstructTest, MemoryEstimateMatchesTheSolverAndGuardsTheLimit) {
  testing::ScratchDir out;
  ReconstructOptions options = FastOptions();
  options.solver.max_iterations = 5;
  options.coarse_levels = 0;
  options.write_slices = false;
  ReconstructResult r = Reconstruct(LoadDataset(Town()), out.path(), options);
  const GridSpec spec = GridSpec::FromJson(r.summary["grid"], "summary");
  // Isotropic prior: one summand per pair of the 5 labels.
  const MemoryEstimate e =
      EstimateReconstructMemory(spec, 5, 10, DataTermKind::kSemantic, /*half_precision=*/false);
  // The solver reports the bytes it actually allocated for its variables.
  EXPECT_NEAR(static_cast<double>(e.solver_bytes), static_cast<double>(r.solver.state_bytes),
              0.02 * static_cast<double>(r.solver.state_bytes));

  // A limit far below the estimate: refused before anything is written.
  options.max_memory_bytes = 1 << 20;
  testing::ScratchDir refused;
  try {
    Reconstruct(LoadDataset(Town()), refused.path() / "out", options);
    FAIL() << "a 1 MiB limit was accepted";
  } catch (const ValueError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("MiB"), std::string::npos) << what;
    EXPECT_NE(what.find("--voxel-size"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(refused.path() / "out" / "labels.vdb"));
}

// A ground plane (z = 0) seen from 10 m straight above by one camera whose
// footprint covers x in [0, 10] of a grid over x in [0, 20]; a second camera
// at z = 0.5 sees only sky over the strip x > 10 (like the town's ROI corners:
// the air above is seen free, the ground under it by no view). With a free
// boundary below the grid, ending the ground at the footprint (a wall of 4
// voxels x 20 = 80 faces) is cheaper than its top over the strip (20 x 20 =
// 400 faces), so the strip comes out free; with ground below the grid, free
// there also pays the 400 bottom faces and the ground runs on.
TEST(GroundBelowGrid, UnseenGroundAlongTheGridEdgeRunsOn) {
  testing::ScratchDir dir;
  Dataset dataset;
  dataset.source = dir.path();
  dataset.labels = LabelSet::DefaultUrban();
  dataset.up = Eigen::Vector3d::UnitZ();
  dataset.roi = Eigen::AlignedBox3d(Eigen::Vector3d(0, 5, -2), Eigen::Vector3d(20, 15, 2));
  dataset.cameras[1] = Camera::Create(CameraModel::kPinhole, 20, 20, {20.0, 20.0, 10.0, 10.0});
  View view;
  view.image_id = 1;
  view.name = "top.png";
  view.camera_id = 1;
  const Eigen::Matrix3d r = Eigen::Vector3d(1, -1, -1).asDiagonal();  // looking down
  view.cam_from_world = Rigid3d::FromRt(r, -r * Eigen::Vector3d(5, 10, 10));
  view.depth_path = dir / "top.depth.exr";
  WriteDepthMap(view.depth_path, FloatImage(20, 20, {"Z"}, 10.0f));
  view.scores_path = dir / "top.scores.exr";
  FloatImage scores(20, 20, {"sky", "ground", "building", "vegetation", "clutter"});
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      for (int c = 0; c < 5; ++c) scores.at(x, y, c) = c == 1 ? 0.9f : 0.025f;
  WriteScoreMap(view.scores_path, scores);
  dataset.views.push_back(view);
  // Sky camera: looking along +x from (0.2, 10, 0.5), pitched up by the half
  // field of view (26.6 deg) so that its lowest row is horizontal.
  View sky = view;
  sky.image_id = 2;
  sky.name = "sky.png";
  const double t = std::atan(0.5);
  Eigen::Matrix3d rs;
  rs.row(0) = Eigen::Vector3d(0, -1, 0);                             // right
  rs.row(1) = Eigen::Vector3d(std::sin(t), 0, -std::cos(t));         // down
  rs.row(2) = Eigen::Vector3d(std::cos(t), 0, std::sin(t));          // forward
  sky.cam_from_world = Rigid3d::FromRt(rs, -rs * Eigen::Vector3d(0.2, 10, 0.5));
  sky.depth_path = dir / "sky.depth.exr";
  WriteDepthMap(sky.depth_path, FloatImage(20, 20, {"Z"}, 0.0f));
  sky.scores_path = dir / "sky.scores.exr";
  FloatImage sky_scores(20, 20, {"sky", "ground", "building", "vegetation", "clutter"});
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x)
      for (int c = 0; c < 5; ++c) sky_scores.at(x, y, c) = c == 0 ? 0.9f : 0.025f;
  WriteScoreMap(sky.scores_path, sky_scores);
  dataset.views.push_back(sky);

  ReconstructOptions options = FastOptions();
  options.write_slices = false;
  options.solver.max_iterations = 400;
  for (const bool below : {true, false}) {
    options.ground_below_grid = below;
    testing::ScratchDir out;
    const LabeledVolume v = Reconstruct(dataset, out.path(), options).volume;
    ASSERT_EQ(v.spec().dims, Eigen::Vector3i(40, 20, 8));
    // Seen: ground below z = 0 (voxel k = 1 spans [-1.5, -1]), free above.
    EXPECT_EQ(v.GetLabel({10, 10, 1}), 1) << below;
    EXPECT_EQ(v.GetLabel({10, 10, 6}), 0) << below;
    // Unseen strip near the far edge.
    EXPECT_EQ(v.GetLabel({36, 10, 1}), below ? 1 : 0) << below;
    EXPECT_EQ(v.GetLabel({36, 10, 6}), 0) << below;
  }
}

}  // namespace
}  // namespace semrec

namespace semrec {
namespace {

// What a cached fusion is keyed on: every option that changes the labels, and
// none of those that only change how they are computed (the evidence budget's
// batches give bit-identical sums: dataterms'
// BatchesAndThreadsDoNotChangeTheSums).
TEST(ReconstructOptions, ResultSignatureKeysOnWhatChangesTheResult) {
  const ReconstructOptions base;
  const auto same = [&base](auto&& change) {
    ReconstructOptions o = base;
    change(o);
    return o.ResultSignature() == base.ResultSignature();
  };
  EXPECT_TRUE(same([](ReconstructOptions& o) { o.dataterm.evidence_budget_mib = 64; }));
  EXPECT_TRUE(same([](ReconstructOptions& o) { o.checkpoint_interval = 10; }));
  EXPECT_TRUE(same([](ReconstructOptions& o) { o.resume = true; }));
  EXPECT_TRUE(same([](ReconstructOptions& o) { o.max_memory_bytes = std::int64_t{1} << 30; }));
  EXPECT_FALSE(same([&base](ReconstructOptions& o) { o.grid.voxel_size_m = base.grid.voxel_size_m + 0.37; }));
  EXPECT_FALSE(same([](ReconstructOptions& o) { o.dataterm.beta = 2; }));
  EXPECT_FALSE(same([](ReconstructOptions& o) { o.solver.max_iterations += 1; }));
  EXPECT_FALSE(same([](ReconstructOptions& o) { o.coarse_levels += 1; }));
  // The options written next to the model keep every field.
  EXPECT_TRUE(base.ToJson()["dataterm"].contains("evidence_budget_mib"));
  EXPECT_TRUE(base.ToJson().contains("resume"));
}

}  // namespace
}  // namespace semrec
