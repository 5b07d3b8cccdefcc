#include "mvs/sfm/posed_dataset.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/dataset/semrec_dataset.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {
namespace fs = std::filesystem;

Dataset TwoViews(const fs::path& images, CameraModel model, std::vector<double> params) {
  Dataset d;
  d.cameras[1] = Camera::Create(model, 64, 48, std::move(params));
  cv::Mat img(48, 64, CV_8UC3);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) img.at<cv::Vec3b>(y, x) = cv::Vec3b(x * 4, y * 5, (x + y) % 256);
  fs::create_directories(images);
  for (int i = 0; i < 2; ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = i == 0 ? "a.png" : "b.png";
    v.camera_id = 1;
    v.cam_from_world.translation = Eigen::Vector3d(-0.5 * i, 0, 0);
    v.image_path = images / v.name;
    cv::imwrite(v.image_path.string(), img);
    d.views.push_back(v);
  }
  return d;
}

TEST(PosedDataset, WritesASelfContainedDatasetWithPinholeCameras) {
  testing::ScratchDir dir;
  const Dataset posed = TwoViews(dir / "in", CameraModel::kSimplePinhole, {50, 32, 24});
  SceneFrameOptions scene;
  scene.align_up = false;
  const Dataset d = WritePosedDataset(posed, dir / "ds", scene);
  EXPECT_TRUE(IsSemrecDataset(dir / "ds"));
  EXPECT_TRUE(fs::exists(dir / "ds" / "scene_frame.json"));
  ASSERT_EQ(d.views.size(), 2u);
  EXPECT_EQ(d.cameras.at(1).model, CameraModel::kPinhole);
  EXPECT_EQ(d.views[0].image_path.parent_path(), fs::weakly_canonical(dir / "ds" / "images"));
  EXPECT_EQ(ReadFileToString(d.views[1].image_path), ReadFileToString(dir / "in" / "b.png"));
}

TEST(PosedDataset, DownscalesLargeImagesWithTheirCamera) {
  testing::ScratchDir dir;
  const Dataset posed = TwoViews(dir / "in", CameraModel::kPinhole, {50, 52, 31, 23});
  SceneFrameOptions scene;
  scene.align_up = false;
  const Dataset d = WritePosedDataset(posed, dir / "ds", scene, /*max_image_size_px=*/32);
  const Camera& cam = d.cameras.at(1);
  EXPECT_EQ(cam.width, 32);
  EXPECT_EQ(cam.height, 24);
  const cv::Mat small = cv::imread(d.views[0].image_path.string());
  EXPECT_EQ(small.cols, 32);
  EXPECT_EQ(small.rows, 24);
  // The same 3D point lands on the same place of the picture, at half the pixels.
  const Camera& big = posed.cameras.at(1);
  const Eigen::Vector3d x(0.3, -0.2, 2.0);
  EXPECT_LT((cam.Project(x) - 0.5 * big.Project(x)).norm(), 1e-9);
}

TEST(PosedDataset, RejectsDistortionAndMissingImages) {
  testing::ScratchDir dir;
  const Dataset distorted = TwoViews(dir / "in", CameraModel::kSimpleRadial, {50, 32, 24, 0.1});
  try {
    WritePosedDataset(distorted, dir / "ds", SceneFrameOptions{});
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos) << e.what();
  }
  Dataset missing = TwoViews(dir / "in2", CameraModel::kPinhole, {50, 50, 32, 24});
  fs::remove(missing.views[1].image_path);
  try {
    WritePosedDataset(missing, dir / "ds2", SceneFrameOptions{});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("b.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(IsSemrecDataset(dir / "ds2"));
}

}  // namespace
}  // namespace semrec
