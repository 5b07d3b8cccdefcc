// The ESPNet networks of ../shared/data/models through OpenCV DNN (skip when
// the shared data is absent).
#include "mvs/scores/segmentation_network.h"

#include <chrono>
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tbb/global_control.h>

#include "engine/core/errors.h"
#include "engine/image/label_png_io.h"
#include "mvs/scores/class_scores.h"
#include "mvs/scores/segmentation_eval.h"
#include "mvs/sfm/image_folder.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

fs::path RepoModel(const std::string& name) {
  return fs::path(SEMREC_SOURCE_DIR) / "mvs" / "models" / name;
}

fs::path CamVid() { return testing::SharedDataDir() / "camvid_0016E5"; }
fs::path Models() { return testing::SharedDataDir() / "models"; }

TEST(SegmentationNetwork, CamVidGivesProbabilitiesOfTheImageSizeInClassOrder) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SegmentationNetwork net = SegmentationNetwork::Load(RepoModel("espnet_camvid_480x360.json"),
                                                      Models());
  const fs::path image = CamVid() / "images" / "0016E5_07959.png";
  const FloatImage probs = net.Run(image);
  ASSERT_EQ(probs.width, 480);
  ASSERT_EQ(probs.height, 360);
  const std::vector<std::string> expected = {"Sky",        "Building", "Pole",       "Road",
                                             "Pavement",   "Tree",     "SignSymbol", "Fence",
                                             "Car",        "Pedestrian", "Bicyclist", "Unlabelled"};
  EXPECT_EQ(probs.channel_names, expected);
  for (int y = 0; y < probs.height; y += 37)
    for (int x = 0; x < probs.width; x += 41) {
      double sum = 0;
      for (int c = 0; c < probs.channels(); ++c) sum += probs.at(x, y, c);
      EXPECT_NEAR(sum, 1.0, 1e-4);
    }
  // The argmax agrees with the frame's ground truth on most pixels: the
  // channel order matches the label ids (Sky = 0, ..., Bicyclist = 10).
  const LabelImage truth = ReadLabelPng(CamVid() / "labels" / "0016E5_07959.png");
  std::vector<std::string> names;
  for (int c = 0; c < 11; ++c) names.push_back(expected[c]);
  ConfusionMatrix n11(names);
  ConfusionMatrix n5(net.model().ScoreChannels());
  AccumulateSegmentation(probs, truth, net.model(), image.string(), &n11, &n5);
  EXPECT_GT(ComputeSegmentationMetrics(n11).pixel_accuracy, 0.85);

  const FloatImage scores = MapToSemrecScores(probs, net.model().ToLabelSet(), image.string());
  const std::vector<std::string> semrec = {"sky", "ground", "building", "vegetation", "clutter"};
  EXPECT_EQ(scores.channel_names, semrec);
  EXPECT_EQ(scores.width, 480);
  EXPECT_EQ(scores.height, 360);
  // Hand check of one pixel: ground = (Road + Pavement) / (1 - Unlabelled).
  const int x = 240, y = 300;
  const double keep = 1.0 - probs.at(x, y, 11);
  EXPECT_NEAR(scores.at(x, y, 1), (probs.at(x, y, 3) + probs.at(x, y, 4)) / keep, 1e-5);
  EXPECT_NEAR(scores.at(x, y, 0), probs.at(x, y, 0) / keep, 1e-5);
}

TEST(SegmentationNetwork, OtherImageSizesAreResizedBothWays) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SegmentationNetwork net = SegmentationNetwork::Load(RepoModel("espnet_camvid_480x360.json"),
                                                      Models());
  cv::Mat bgr = cv::imread((CamVid() / "images" / "0016E5_07959.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  cv::Mat small, rgb;
  cv::resize(bgr, small, cv::Size(240, 180), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB);
  const FloatImage half = net.Run(240, 180, {rgb.data, rgb.total() * 3});
  EXPECT_EQ(half.width, 240);
  EXPECT_EQ(half.height, 180);
  // Same classes as the full-size run on most pixels (compared at 240x180).
  const FloatImage full = ResizeScores(net.Run(CamVid() / "images" / "0016E5_07959.png"), 240, 180);
  int agree = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 240; ++x) {
      int a = 0, b = 0;
      for (int c = 1; c < 12; ++c) {
        if (half.at(x, y, c) > half.at(x, y, a)) a = c;
        if (full.at(x, y, c) > full.at(x, y, b)) b = c;
      }
      agree += a == b;
    }
  EXPECT_GT(agree, 0.8 * 240 * 180);
  EXPECT_THROW(net.Run(240, 180, {rgb.data, 100}), ValueError);
  EXPECT_THROW(net.Run(CamVid() / "missing.png"), IoError);
}

TEST(SegmentationNetwork, SameProbabilitiesWithOneOrTwoThreads) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SegmentationNetwork net = SegmentationNetwork::Load(RepoModel("espnet_camvid_480x360.json"),
                                                      Models());
  const fs::path image = CamVid() / "images" / "0016E5_07961.png";
  FloatImage one;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = net.Run(image);
  }
  const FloatImage two = net.Run(image);
  ASSERT_EQ(one.data.size(), two.data.size());
  EXPECT_TRUE(one.data == two.data);
}

TEST(SegmentationNetwork, CityscapesLoadsAndGivesTwentyClasses) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SegmentationNetwork net =
      SegmentationNetwork::Load(RepoModel("espnet_cityscapes_1024x512.json"), Models());
  const FloatImage probs = net.Run(CamVid() / "images" / "0016E5_07959.png");
  EXPECT_EQ(probs.width, 480);
  EXPECT_EQ(probs.height, 360);
  EXPECT_EQ(probs.channels(), 20);
  EXPECT_EQ(probs.channel_names[10], "sky");
  // Street scene: road (0) wins at the bottom centre, sky (10) near the top.
  auto argmax = [&](int x, int y) {
    int best = 0;
    for (int c = 1; c < 20; ++c)
      if (probs.at(x, y, c) > probs.at(x, y, best)) best = c;
    return best;
  };
  EXPECT_EQ(argmax(240, 350), 0);
}

// The reference figures of ../shared/data/README.md on all 101 frames.
TEST(SegmentationNetwork, CamVid0016E5ReferenceFigures) {
  SEMREC_REQUIRE_SHARED_DATA("models");
  SEMREC_REQUIRE_SHARED_DATA("camvid_0016E5");
  SegmentationNetwork net = SegmentationNetwork::Load(RepoModel("espnet_camvid_480x360.json"),
                                                      Models());
  const auto images = ListImages(CamVid() / "images");
  ASSERT_EQ(images.size(), 101u);
  const auto t0 = std::chrono::steady_clock::now();
  const SegmentationEvalReport r = EvaluateSegmentation(net, images, CamVid() / "labels");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s%.2f s in all\n", FormatSegmentationReport(r).c_str(), s);
  EXPECT_EQ(r.network.class_names.size(), 11u);
  EXPECT_EQ(r.semrec.class_names.size(), 5u);
  EXPECT_NEAR(r.network.miou, 0.686, 0.005);
  EXPECT_NEAR(r.network.pixel_accuracy, 0.932, 0.005);
  EXPECT_NEAR(r.semrec.miou, 0.873, 0.005);
}

}  // namespace
}  // namespace semrec
