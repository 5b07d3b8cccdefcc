// The per-dataset driver: maps written per view and read back, resumable,
// cancellable, and bad images reported with their file.
#include "mvs/stereo/depth_maps.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <opencv2/imgcodecs.hpp>

#include "engine/core/errors.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/map_io.h"
#include "mvs/stereo/depth_accuracy.h"
#include "tests/support/test_support.h"
#include "textured_plane.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using testing::PoseAt;
using testing::ScratchDir;
using testing::TestCamera;
using testing::TexturedPlane;

// Three views of a textured plane at z = 5, images as PNG, true depth as EXR.
Dataset MakeDataset(const fs::path& dir) {
  const TexturedPlane plane = TexturedPlane::Make({0.1, 0, 1}, {0, 0, 5}, 21);
  Dataset d;
  d.cameras[1] = TestCamera(160, 120);
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-4, -4, 3), Eigen::Vector3d(4, 4, 8));
  const std::vector<double> xs = {0.0, 0.4, -0.4};
  for (size_t i = 0; i < xs.size(); ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.camera_id = 1;
    v.name = fmt::format("v{}.png", i);
    v.image_path = dir / "images" / v.name;
    v.cam_from_world = PoseAt({xs[i], 0, 0});
    FloatImage truth;
    const StereoView sv = plane.Render(d.cameras[1], v.cam_from_world, &truth);
    cv::Mat png(sv.grey.height, sv.grey.width, CV_8U);
    for (int y = 0; y < png.rows; ++y)
      for (int x = 0; x < png.cols; ++x)
        png.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(255 * sv.grey.at(x, y)));
    fs::create_directories(v.image_path.parent_path());
    cv::imwrite(v.image_path.string(), png);
    WriteDepthMap(dir / "gt" / fmt::format("v{}.exr", i), truth);
    d.views.push_back(v);
  }
  return d;
}

TEST(ComputeDepthMaps, WritesReadableMapsAndResumes) {
  ScratchDir dir;
  const Dataset d = MakeDataset(dir.path());
  PlaneSweepOptions o;
  o.num_planes = 64;
  o.best_k = 1;
  const DepthMapsSummary s = ComputeDepthMaps(d, dir.path(), o);
  EXPECT_EQ(s.computed, 3);
  EXPECT_EQ(s.skipped, 0);
  for (const View& v : d.views) {
    const FloatImage depth = ReadDepthMap(SemrecMapPath(dir.path(), MapKind::kDepth, v.name));
    const FloatImage conf = ReadConfidenceMap(SemrecMapPath(dir.path(), MapKind::kConfidence, v.name));
    EXPECT_EQ(depth.width, 160);
    EXPECT_EQ(conf.height, 120);
    for (size_t i = 0; i < depth.data.size(); ++i) EXPECT_EQ(depth.data[i] > 0, conf.data[i] > 0);
  }
  const DepthAccuracy a = EvaluateDepthMaps(d, dir.path(), dir / "gt");
  EXPECT_EQ(a.views, 3);
  EXPECT_GE(a.Within1(), 0.9);  // 8-bit images of a plane: 90% of valid pixels within 1%
  EXPECT_GE(a.Completeness(), 0.5);
  EXPECT_EQ(a.valid_px, s.valid_px);

  // Resumable: existing maps are kept unless overwrite.
  const fs::path first = SemrecMapPath(dir.path(), MapKind::kDepth, d.views[0].name);
  const auto stamp = fs::last_write_time(first);
  const DepthMapsSummary again = ComputeDepthMaps(d, dir.path(), o);
  EXPECT_EQ(again.computed, 0);
  EXPECT_EQ(again.skipped, 3);
  EXPECT_EQ(fs::last_write_time(first), stamp);
  fs::remove(SemrecMapPath(dir.path(), MapKind::kConfidence, d.views[1].name));
  const DepthMapsSummary partial = ComputeDepthMaps(d, dir.path(), o);
  EXPECT_EQ(partial.computed, 1);
  EXPECT_EQ(partial.skipped, 2);
  o.overwrite = true;
  EXPECT_EQ(ComputeDepthMaps(d, dir.path(), o).computed, 3);
}

TEST(ComputeDepthMaps, CancelWritesNothing) {
  ScratchDir dir;
  const Dataset d = MakeDataset(dir.path());
  PlaneSweepOptions o;
  o.num_planes = 16;
  EXPECT_THROW(ComputeDepthMaps(d, dir.path(), o, [](int, int) { return false; }), CancelledError);
  EXPECT_FALSE(fs::exists(dir / "depth"));
}

TEST(ComputeDepthMaps, BadImagesNameTheFile) {
  ScratchDir dir;
  Dataset d = MakeDataset(dir.path());
  PlaneSweepOptions o;
  o.num_planes = 16;
  testing::WriteBytes(d.views[1].image_path, "not a png");
  try {
    ComputeDepthMaps(d, dir.path(), o);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("v1.png"), std::string::npos) << e.what();
  }
  d = MakeDataset(dir.path());
  d.cameras[1] = TestCamera(150, 120);  // images are 160 wide
  // Every view fails; the error names the first one whatever the thread count.
  for (int threads : {1, 2, 4}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    try {
      ComputeDepthMaps(d, dir.path(), o);
      FAIL() << "expected ValueError";
    } catch (const ValueError& e) {
      EXPECT_NE(std::string(e.what()).find("v0.png"), std::string::npos) << threads << ": " << e.what();
    }
  }
  o.best_k = 9;
  EXPECT_THROW(ComputeDepthMaps(d, dir.path(), o), ValueError);
}

}  // namespace
}  // namespace semrec
