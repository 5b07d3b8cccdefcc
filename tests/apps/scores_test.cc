// `semrec scores`: score maps imported from label images (resumable), the
// network's evaluation against label PNGs, and clear errors.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
constexpr auto Semrec = testing::RunSemrec;

// The CamVid description (as mvs/models/espnet_camvid_480x360.json).
const char* kCamVidModel = R"({"semrec_model_version": 1, "name": "camvid",
  "network": "espnet_camvid_480x360.onnx",
  "input": {"width": 480, "height": 360, "channel_order": "BGR",
            "mean": [110.5, 109.1, 106.1], "std": [77.6, 78.6, 78.3], "scale": 0.00392156862745098},
  "output": "logits", "labels": ["ground", "building", "vegetation", "clutter"],
  "classes": [{"name": "Sky", "to": "sky"}, {"name": "Building", "to": "building"},
    {"name": "Pole", "to": "clutter"}, {"name": "Road", "to": "ground"},
    {"name": "Pavement", "to": "ground"}, {"name": "Tree", "to": "vegetation"},
    {"name": "SignSymbol", "to": "clutter"}, {"name": "Fence", "to": "clutter"},
    {"name": "Car", "to": "clutter"}, {"name": "Pedestrian", "to": "clutter"},
    {"name": "Bicyclist", "to": "clutter"}, {"name": "Unlabelled", "to": "ignore"}]})";

TEST(ScoresCommand, ImportsLabelPngsResumablyAndEvaluatesTheNetwork) {
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SEMREC_REQUIRE_SHARED_DATA("models");
  const fs::path camvid = testing::SharedDataDir() / "camvid_0016E5";
  testing::ScratchDir dir;
  WriteTextFileAtomically(dir / "camvid.json", kCamVidModel);
  std::string out;
  ASSERT_EQ(Semrec("convert '" + (camvid / "colmap_sparse").string() + "' --out '" +
                       (dir / "ws").string() + "' --to semrec",
                   &out),
            0)
      << out;
  const std::string import = "scores '" + (dir / "ws").string() + "' --from-labels '" +
                             (camvid / "labels").string() + "' --model '" +
                             (dir / "camvid.json").string() + "'";
  ASSERT_EQ(Semrec(import, &out), 0) << out;
  EXPECT_NE(out.find("101 written, 0 kept"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir / "ws" / "scores" / "0016E5_07959.exr"));
  ASSERT_EQ(Semrec(import, &out), 0) << out;
  EXPECT_NE(out.find("0 written, 101 kept"), std::string::npos) << out;

  // --eval on three frames (a folder of images).
  fs::create_directories(dir / "three");
  for (const char* f : {"0016E5_07959.png", "0016E5_07961.png", "0016E5_07963.png"})
    fs::create_symlink(camvid / "images" / f, dir / "three" / f);
  ASSERT_EQ(Semrec("scores '" + (dir / "three").string() + "' --model '" +
                       (dir / "camvid.json").string() + "' --model-dir '" +
                       (testing::SharedDataDir() / "models").string() + "' --eval '" +
                       (camvid / "labels").string() + "' --json '" +
                       (dir / "eval.json").string() + "'",
                   &out),
            0)
      << out;
  const nlohmann::json j = nlohmann::json::parse(ReadFileToString(dir / "eval.json"));
  EXPECT_EQ(j["num_images"], 3);
  EXPECT_EQ(j["network_classes"]["iou"].size(), 11u);
  EXPECT_EQ(j["semrec_classes"]["iou"].size(), 5u);
  EXPECT_GT(j["semrec_classes"]["miou"].get<double>(), 0.7);
  EXPECT_LE(j["semrec_classes"]["miou"].get<double>(), 1.0);
}

TEST(ScoresCommand, ErrorsNameTheProblem) {
  testing::ScratchDir dir;
  WriteTextFileAtomically(dir / "camvid.json", kCamVidModel);
  std::string out;
  // Not a semrec dataset and no --out.
  fs::create_directories(dir / "model");
  WriteTextFileAtomically(dir / "model" / "cameras.txt", "");
  WriteTextFileAtomically(dir / "model" / "images.txt", "");
  WriteTextFileAtomically(dir / "model" / "points3D.txt", "");
  EXPECT_EQ(Semrec("scores '" + (dir / "model").string() + "' --model '" +
                       (dir / "camvid.json").string() + "'",
                   &out),
            1);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  // A description with an unknown target names the file and the key.
  WriteTextFileAtomically(dir / "bad.json", std::string(kCamVidModel).replace(
                                                std::string(kCamVidModel).find("\"clutter\"}"),
                                                9, "\"lamp\""));
  EXPECT_EQ(Semrec("scores '" + (dir / "model").string() + "' --out '" + (dir / "ws").string() +
                       "' --model '" + (dir / "bad.json").string() + "'",
                   &out),
            1);
  EXPECT_NE(out.find("bad.json"), std::string::npos) << out;
  EXPECT_NE(out.find("classes[2].to"), std::string::npos) << out;
  EXPECT_NE(out.find("lamp"), std::string::npos) << out;
}

}  // namespace
}  // namespace semrec
