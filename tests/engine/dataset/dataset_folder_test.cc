// semrec dataset folders, COLMAP workspaces, LoadDataset's detection and DescribeDataset.
#include <filesystem>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/colmap_model.h"
#include "engine/dataset/colmap_workspace.h"
#include "engine/dataset/describe.h"
#include "engine/dataset/load_dataset.h"
#include "engine/dataset/semrec_dataset.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;

namespace semrec {
namespace {

using testing::ScratchDir;
using testing::SharedDataDir;
using testing::WriteBytes;

Dataset Small() {
  Dataset d;
  d.cameras.emplace(1, Camera::Create(CameraModel::kPinhole, 64, 48, {50, 50, 32, 24}));
  for (std::uint32_t i = 1; i <= 3; ++i) {
    View v;
    v.image_id = i;
    v.name = "sub/img" + std::to_string(i) + ".png";
    v.camera_id = 1;
    v.cam_from_world.translation = Eigen::Vector3d(0, 0, i);
    d.views.push_back(v);
  }
  return d;
}

template <typename E>
std::string Message(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected exception";
  return "";
}

TEST(SemrecDatasetTest, RoundTripWithMaps) {
  ScratchDir dir;
  Dataset d = Small();
  d.labels = LabelSet();
  d.labels.Add("wall", {1, 2, 3});
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(1, 2, 3.5));
  d.up = Eigen::Vector3d(0, 0, 1);
  d.scale_m_per_unit = 0.25;
  d.scale_known = true;
  d.image_dir = dir / "images";
  WriteSemrecDataset(d, dir.path());
  EXPECT_TRUE(IsSemrecDataset(dir.path()));
  // Maps of the first view only; other code writes them, here empty files do.
  EXPECT_EQ(SemrecMapPath(dir.path(), MapKind::kDepth, d.views[0].name), dir / "depth/sub/img1.exr");
  for (MapKind k : {MapKind::kDepth, MapKind::kConfidence, MapKind::kScores, MapKind::kLabels})
    WriteBytes(SemrecMapPath(dir.path(), k, d.views[0].name), "");
  const Dataset r = ReadSemrecDataset(dir.path());
  EXPECT_EQ(r.source_format, "semrec");
  EXPECT_EQ(r.labels, d.labels);
  EXPECT_EQ(r.roi.min(), d.roi.min());
  EXPECT_EQ(r.roi.max(), d.roi.max());
  ASSERT_TRUE(r.up.has_value());
  EXPECT_EQ(*r.up, *d.up);
  EXPECT_EQ(r.scale_m_per_unit, 0.25);
  EXPECT_TRUE(r.scale_known);
  EXPECT_EQ(r.cameras, d.cameras);
  ASSERT_EQ(r.views.size(), 3u);
  EXPECT_EQ(r.views[0].image_path, dir / "images/sub/img1.png");
  EXPECT_EQ(r.views[0].depth_path, dir / "depth/sub/img1.exr");
  EXPECT_EQ(r.views[0].confidence_path, dir / "confidence/sub/img1.exr");
  EXPECT_EQ(r.views[0].scores_path, dir / "scores/sub/img1.exr");
  EXPECT_EQ(r.views[0].labels_path, dir / "labels/sub/img1.png");
  EXPECT_TRUE(r.views[1].depth_path.empty());
  // An empty roi and an unknown up survive too.
  d.roi.setEmpty();
  d.up.reset();
  WriteSemrecDataset(d, dir / "b");
  const Dataset rb = ReadSemrecDataset(dir / "b");
  EXPECT_TRUE(rb.roi.isEmpty());
  EXPECT_FALSE(rb.up.has_value());
  // An unknown scale stays unknown, even at a value other than 1 (a COLMAP
  // model converted as it is has 1 and no scale).
  d.scale_known = false;
  WriteSemrecDataset(d, dir / "c");
  EXPECT_FALSE(ReadSemrecDataset(dir / "c").scale_known);
  // Files written before the field: metric camera formats, or a scale set
  // other than 1, had a known scale.
  for (const auto& [format, scale, known] :
       {std::tuple{"strecha", 1.0, true}, std::tuple{"middlebury", 1.0, true},
        std::tuple{"colmap-bin", 1.0, false}, std::tuple{"colmap-bin", 0.25, true}}) {
    const fs::path file = dir / "c" / "dataset.json";
    nlohmann::json j = nlohmann::json::parse(ReadFileToString(file));
    j.erase("scale_known");
    j["source_format"] = format;
    j["scale_m_per_unit"] = scale;
    WriteBytes(file, j.dump());
    EXPECT_EQ(ReadSemrecDataset(dir / "c").scale_known, known) << format << " " << scale;
  }
}

// Only the region changes; every other key, the sparse model and the maps stay.
TEST(SemrecDatasetTest, RoiAloneIsRewritten) {
  ScratchDir dir;
  Dataset d = Small();
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(1, 2, 3.5));
  d.source = "/somewhere/else";
  d.source_format = "colmap-bin";
  d.scale_known = true;
  WriteSemrecDataset(d, dir.path());
  WriteBytes(SemrecMapPath(dir.path(), MapKind::kDepth, d.views[0].name), "");
  const std::string sparse_before = ReadFileToString(dir / "sparse" / "images.txt");
  nlohmann::json before = nlohmann::json::parse(ReadFileToString(dir / "dataset.json"));
  const Eigen::AlignedBox3d roi(Eigen::Vector3d(-4, -5, -6), Eigen::Vector3d(0.125, 7, 8));
  WriteSemrecDatasetRoi(dir.path(), roi);
  const Dataset r = ReadSemrecDataset(dir.path());
  EXPECT_EQ(r.roi.min(), roi.min());
  EXPECT_EQ(r.roi.max(), roi.max());
  EXPECT_EQ(r.views[0].depth_path, dir / "depth/sub/img1.exr");
  nlohmann::json after = nlohmann::json::parse(ReadFileToString(dir / "dataset.json"));
  before.erase("roi");
  after.erase("roi");
  EXPECT_EQ(after, before);  // "source" and "source_format" included
  EXPECT_EQ(ReadFileToString(dir / "sparse" / "images.txt"), sparse_before);
  WriteSemrecDatasetRoi(dir.path(), Eigen::AlignedBox3d());
  EXPECT_TRUE(ReadSemrecDataset(dir.path()).roi.isEmpty());
  // A folder without dataset.json, and one whose dataset.json is not an object.
  EXPECT_NE(Message<IoError>([&] { WriteSemrecDatasetRoi(dir / "none", roi); }).find("none"), std::string::npos);
  WriteBytes(dir / "bad" / "dataset.json", "[1, 2]");
  EXPECT_NE(Message<FormatError>([&] { WriteSemrecDatasetRoi(dir / "bad", roi); }).find("not a JSON object"),
            std::string::npos);
}

TEST(SemrecDatasetTest, BadJsonNamesFileAndKey) {
  ScratchDir dir;
  WriteSemrecDataset(Small(), dir.path());
  const fs::path file = dir / "dataset.json";
  const nlohmann::json good = nlohmann::json::parse(ReadFileToString(file));
  struct Case {
    std::string key;
    nlohmann::json value;
    std::string expect;
  };
  for (const Case& c : std::vector<Case>{
           {"semrec_dataset_version", 99, "99"},
           {"scale_m_per_unit", -1.0, "scale_m_per_unit"},
           {"scale_known", "yes", "scale_known"},
           {"up", {0, 0}, "'up'"},
           {"roi", {{"min", {1, 1, 1}}, {"max", {0, 0, 0}}}, "exceeds max"},
           {"maps", 3, "'maps'"},
       }) {
    nlohmann::json j = good;
    j[c.key] = c.value;
    WriteBytes(file, j.dump());
    const std::string what = Message<FormatError>([&] { ReadSemrecDataset(dir.path()); });
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
    EXPECT_NE(what.find(c.expect), std::string::npos) << what;
  }
  WriteBytes(file, "{\"semrec_dataset_version\": 1,");
  EXPECT_NE(Message<FormatError>([&] { ReadSemrecDataset(dir.path()); }).find("not valid JSON"),
            std::string::npos);
}

TEST(LoadDatasetTest, DetectsEveryLayout) {
  ScratchDir dir;
  const Dataset d = Small();
  WriteSemrecDataset(d, dir / "semrec");
  EXPECT_EQ(LoadDataset(dir / "semrec").source_format, "semrec");
  EXPECT_EQ(LoadDataset(dir / "semrec" / "dataset.json").source_format, "semrec");
  WriteColmapModel(d, dir / "model_txt", ColmapModelFormat::kText);
  EXPECT_EQ(LoadDataset(dir / "model_txt").source_format, "colmap-text");
  EXPECT_EQ(LoadDataset(dir / "model_txt" / "cameras.txt").source_format, "colmap-text");
  WriteColmapModel(d, dir / "model_bin", ColmapModelFormat::kBinary);
  EXPECT_EQ(LoadDataset(dir / "model_bin").source_format, "colmap-bin");
  // A workspace with sparse/0 and one geometric depth map.
  WriteColmapModel(d, dir / "ws/sparse/0", ColmapModelFormat::kBinary);
  WriteBytes(ColmapDepthMapPath(dir / "ws", d.views[1].name, "geometric"), "");
  WriteBytes(ColmapDepthMapPath(dir / "ws", d.views[2].name, "photometric"), "");
  const Dataset ws = LoadDataset(dir / "ws");
  EXPECT_EQ(ws.source_format, "colmap-workspace");
  EXPECT_TRUE(ws.views[0].depth_path.empty());
  EXPECT_EQ(ws.views[1].depth_path, dir / "ws/stereo/depth_maps/sub/img2.png.geometric.bin");
  EXPECT_EQ(ws.views[2].depth_path, dir / "ws/stereo/depth_maps/sub/img3.png.photometric.bin");
  EXPECT_EQ(ws.views[0].image_path, dir / "ws/images/sub/img1.png");
  // Nothing recognisable.
  fs::create_directories(dir / "empty");
  WriteBytes(dir / "empty/readme.txt", "hello");
  const std::string what = Message<FormatError>([&] { LoadDataset(dir / "empty"); });
  EXPECT_NE(what.find((dir / "empty").string()), std::string::npos) << what;
  EXPECT_NE(what.find("looked for"), std::string::npos) << what;
  EXPECT_NE(what.find("_par.txt"), std::string::npos) << what;
  EXPECT_THROW(LoadDataset(dir / "missing"), IoError);
  EXPECT_THROW(LoadDataset(dir / "empty/readme.txt"), FormatError);
  EXPECT_EQ(ParseDatasetFormat("colmap-bin"), DatasetFormat::kColmapBinary);
  EXPECT_NE(Message<ValueError>([] { ParseDatasetFormat("ply"); }).find("'ply'"), std::string::npos);
}

TEST(LoadDatasetTest, SharedDatasets) {
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5/colmap_sparse");
  const Dataset camvid = LoadDataset(SharedDataDir() / "camvid_0016E5/colmap_sparse");
  EXPECT_EQ(camvid.views.size(), 101u);
  EXPECT_EQ(camvid.image_dir, SharedDataDir() / "camvid_0016E5/images");
  if (fs::exists(SharedDataDir() / "fountain-P11")) {
    const Dataset f = LoadDataset(SharedDataDir() / "fountain-P11");
    EXPECT_EQ(f.source_format, "strecha");
    EXPECT_EQ(f.views.size(), 11u);
  }
  if (fs::exists(SharedDataDir() / "templeRing")) {
    const Dataset t = LoadDataset(SharedDataDir() / "templeRing");
    EXPECT_EQ(t.source_format, "middlebury");
    EXPECT_EQ(t.views.size(), 47u);
  }
}

TEST(DescribeDatasetTest, CountsAndBoxes) {
  ScratchDir dir;
  Dataset d = Small();
  d.cameras.emplace(2, Camera::Create(CameraModel::kSimpleRadial, 64, 48, {50, 32, 24, 0.1}));
  d.views[2].camera_id = 2;
  WriteBytes(dir / "a.png", "");
  WriteBytes(dir / "d.exr", "");
  d.views[0].image_path = dir / "a.png";
  d.views[1].image_path = dir / "gone.png";  // named but absent: not counted
  d.views[0].depth_path = dir / "d.exr";
  d.views[1].labels_path = dir / "a.png";
  for (int i = 0; i <= 100; ++i)
    d.points.push_back({static_cast<std::uint64_t>(i + 1), {static_cast<double>(i), -i * 2.0, 5.0}, {}, 0, {}});
  const DatasetSummary s = DescribeDataset(d);
  EXPECT_EQ(s.num_views, 3u);
  EXPECT_EQ(s.num_cameras, 2u);
  ASSERT_EQ(s.camera_groups.size(), 2u);
  EXPECT_EQ(s.camera_groups[0].model, CameraModel::kPinhole);
  EXPECT_EQ(s.camera_groups[0].num_views, 2u);
  EXPECT_EQ(s.camera_groups[1].model, CameraModel::kSimpleRadial);
  EXPECT_EQ(s.camera_groups[1].num_views, 1u);
  EXPECT_EQ(s.num_images, 1u);
  EXPECT_EQ(s.num_depth_maps, 1u);
  EXPECT_EQ(s.num_label_maps, 1u);
  EXPECT_EQ(s.num_score_maps, 0u);
  EXPECT_EQ(s.num_points, 101u);
  ASSERT_TRUE(s.points_box && s.points_box_robust);
  EXPECT_EQ(s.points_box->min(), Eigen::Vector3d(0, -200, 5));
  EXPECT_EQ(s.points_box->max(), Eigen::Vector3d(100, 0, 5));
  EXPECT_EQ(s.points_box_robust->min(), Eigen::Vector3d(1, -198, 5));
  EXPECT_EQ(s.points_box_robust->max(), Eigen::Vector3d(99, -2, 5));
  EXPECT_EQ(s.label_names, (std::vector<std::string>{"free", "ground", "building", "vegetation", "clutter"}));
  const std::string text = s.ToText();
  EXPECT_NE(text.find("views: 3\n"), std::string::npos) << text;
  EXPECT_NE(text.find("1 camera(s) SIMPLE_RADIAL 64x48, used by 1 view(s)"), std::string::npos) << text;
  const nlohmann::json j = s.ToJson();
  EXPECT_EQ(j["num_views"], 3);
  EXPECT_EQ(j["maps"]["depth"], 1);
  EXPECT_EQ(j["camera_groups"][1]["model"], "SIMPLE_RADIAL");
  EXPECT_FALSE(QuantileBox({}, 0.01, 0.99).has_value());
}

}  // namespace
}  // namespace semrec
