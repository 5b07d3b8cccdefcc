// ComputeScoreMaps: imports of other tools' label images and score maps
// (no network), resumability, checks; and with the shared data, the network
// path end to end on a few CamVid frames.
#include "mvs/scores/score_maps.h"

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "engine/dataset/load_dataset.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/exr_io.h"
#include "engine/image/label_png_io.h"
#include "engine/image/map_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

Dataset TinyDataset(int w, int h) {
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, w, h, {10, 10, w / 2.0, h / 2.0});
  for (int i = 0; i < 2; ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.camera_id = 1;
    v.name = "sub/v" + std::to_string(i) + ".jpg";
    d.views.push_back(v);
  }
  return d;
}

const std::vector<std::string> kChannels = {"sky", "ground", "building", "vegetation", "clutter"};

TEST(ScoreMaps, ImportsLabelImagesAndKeepsExistingMaps) {
  testing::ScratchDir dir;
  const Dataset d = TinyDataset(3, 2);
  for (int i = 0; i < 2; ++i) {
    LabelImage l(3, 2, static_cast<std::uint16_t>(i + 1));  // ground, building
    l.at(0, 0) = 0;                                          // sky
    WriteLabelPng(dir / "theirs" / "sub" / ("v" + std::to_string(i) + ".png"), l);
  }
  ScoreOptions o;
  o.from_labels = dir / "theirs";
  o.label_confidence = 0.8;
  o.half_float = false;
  const ScoreSummary s = ComputeScoreMaps(d, dir / "ws", o);
  EXPECT_EQ(s.computed, 2);
  EXPECT_EQ(s.skipped, 0);
  EXPECT_EQ(s.channels, kChannels);
  const fs::path p1 = SemrecMapPath(dir / "ws", MapKind::kScores, "sub/v1.jpg");
  const FloatImage m = ReadScoreMap(p1, kChannels);
  EXPECT_EQ(m.width, 3);
  EXPECT_FLOAT_EQ(m.at(0, 0, 0), 0.8f);
  EXPECT_FLOAT_EQ(m.at(0, 0, 1), 0.05f);
  EXPECT_FLOAT_EQ(m.at(2, 1, 2), 0.8f);  // building
  EXPECT_EQ(ReadExr(p1).channel_names, kChannels);  // channel order kept in the file

  // Resumable: a second run keeps both; --overwrite recomputes.
  const auto before = fs::last_write_time(p1);
  const ScoreSummary again = ComputeScoreMaps(d, dir / "ws", o);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.skipped, 2);
  EXPECT_EQ(fs::last_write_time(p1), before);
  fs::remove(SemrecMapPath(dir / "ws", MapKind::kScores, "sub/v0.jpg"));
  EXPECT_EQ(ComputeScoreMaps(d, dir / "ws", o).computed, 1);
  o.overwrite = true;
  EXPECT_EQ(ComputeScoreMaps(d, dir / "ws", o).computed, 2);
}

TEST(ScoreMaps, ImportsScoreMapsThroughAModelsClassesAndResizes) {
  testing::ScratchDir dir;
  const Dataset d = TinyDataset(4, 2);
  for (int i = 0; i < 2; ++i) {
    FloatImage theirs(2, 1, {"Unlabelled", "Tree", "Sky", "Road"});
    theirs.at(0, 0, 0) = 0.5f;  // renormalised away
    theirs.at(0, 0, 1) = 0.25f;
    theirs.at(0, 0, 3) = 0.25f;
    theirs.at(1, 0, 2) = 1.0f;
    WriteExr(dir / "theirs" / "sub" / ("v" + std::to_string(i) + ".exr"), theirs);
  }
  ScoreOptions o;
  o.model = fs::path(SEMREC_SOURCE_DIR) / "mvs/models/espnet_camvid_480x360.json";
  o.from_scores = dir / "theirs";
  o.half_float = false;
  ComputeScoreMaps(d, dir / "ws", o);
  const FloatImage m =
      ReadScoreMap(SemrecMapPath(dir / "ws", MapKind::kScores, "sub/v0.jpg"), kChannels);
  ASSERT_EQ(m.width, 4);
  ASSERT_EQ(m.height, 2);
  // x = 0 is the first source pixel (clamped): vegetation 0.5, ground 0.5.
  EXPECT_NEAR(m.at(0, 1, 3), 0.5, 1e-6);
  EXPECT_NEAR(m.at(0, 1, 1), 0.5, 1e-6);
  // x = 1 is 0.75 / 0.25 of the two source pixels.
  EXPECT_NEAR(m.at(1, 0, 0), 0.25, 1e-6);
  EXPECT_NEAR(m.at(1, 0, 3), 0.75 * 0.5, 1e-6);
}

TEST(ScoreMaps, BadOptionsAndMissingInputsNameTheProblem) {
  testing::ScratchDir dir;
  const Dataset d = TinyDataset(3, 2);
  ScoreOptions none;
  std::string why;
  EXPECT_FALSE(none.Check(&why));
  EXPECT_NE(why.find("model"), std::string::npos) << why;
  ScoreOptions both;
  both.from_labels = "a";
  both.from_scores = "b";
  EXPECT_FALSE(both.Check(&why));
  EXPECT_THROW(ComputeScoreMaps(d, dir / "ws", both), ValueError);
  ScoreOptions conf;
  conf.from_labels = "a";
  conf.label_confidence = 1.5;
  EXPECT_FALSE(conf.Check(&why));
  EXPECT_NE(why.find("label_confidence = 1.5"), std::string::npos) << why;

  ScoreOptions missing;
  missing.from_labels = dir / "nothing";
  try {
    ComputeScoreMaps(d, dir / "ws", missing);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("v0.png"), std::string::npos) << e.what();
  }
  // A label image of the wrong size.
  WriteLabelPng(dir / "small" / "sub" / "v0.png", LabelImage(2, 2));
  ScoreOptions small;
  small.from_labels = dir / "small";
  EXPECT_THROW(ComputeScoreMaps(d, dir / "ws", small), ValueError);
  EXPECT_FALSE(fs::exists(SemrecMapPath(dir / "ws", MapKind::kScores, "sub/v0.jpg")));

  // Score channels must be labels of the dataset.
  Dataset other = d;
  other.labels = LabelSet();
  other.labels.Add("wall", {1, 2, 3});
  ScoreOptions model;
  model.model = fs::path(SEMREC_SOURCE_DIR) / "mvs/models/espnet_camvid_480x360.json";
  EXPECT_THROW(ComputeScoreMaps(other, dir / "ws", model), ValueError);
  // A network file that is not in the given folder: the error names it.
  model.model_dir = dir.path();
  try {
    ComputeScoreMaps(d, dir / "ws", model);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("espnet_camvid_480x360.onnx"), std::string::npos)
        << e.what();
  }
}

TEST(ScoreMaps, NetworkWritesScoreMapsForCamVidViews) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  Dataset d = LoadDataset(testing::SharedDataDir() / "camvid_0016E5" / "colmap_sparse");
  d.views.resize(2);  // two frames keep it quick
  testing::ScratchDir dir;
  ScoreOptions o;
  o.model = fs::path(SEMREC_SOURCE_DIR) / "mvs/models/espnet_camvid_480x360.json";
  o.model_dir = testing::SharedDataDir() / "models";
  const ScoreSummary s = ComputeScoreMaps(d, dir.path(), o);
  EXPECT_EQ(s.computed, 2);
  EXPECT_EQ(s.network, testing::SharedDataDir() / "models" / "espnet_camvid_480x360.onnx");
  for (const View& v : d.views) {
    const fs::path p = SemrecMapPath(dir.path(), MapKind::kScores, v.name);
    const FloatImage m = ReadExr(p);
    EXPECT_EQ(m.channel_names, kChannels);
    EXPECT_EQ(m.width, 480);
    EXPECT_EQ(m.height, 360);
    // Probabilities (half floats): each pixel sums to 1; sky dominates the
    // top centre of these street frames, ground the bottom centre.
    for (int y = 0; y < 360; y += 45)
      for (int x = 0; x < 480; x += 60) {
        double sum = 0;
        for (int c = 0; c < 5; ++c) sum += m.at(x, y, c);
        EXPECT_NEAR(sum, 1.0, 5e-3);
      }
    EXPECT_GT(m.at(240, 355, 1), 0.5f) << v.name;
  }
}

}  // namespace
}  // namespace semrec
