// The sweep on exact renders of textured planes: fronto-parallel and slanted
// planes are recovered; results do not depend on the thread count.
#include "mvs/stereo/plane_sweep.h"

#include <cstdio>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "engine/core/errors.h"
#include "textured_plane.h"

namespace semrec {
namespace {

using testing::PoseAt;
using testing::TestCamera;
using testing::TexturedPlane;

struct Scene {
  StereoView ref;
  std::vector<StereoView> neighbors;
  FloatImage truth;
};

Scene RenderScene(const TexturedPlane& plane) {
  const Camera cam = TestCamera();
  Scene s;
  s.ref = plane.Render(cam, PoseAt({0, 0, 0}), &s.truth);
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.4, 0, 0), Eigen::Vector3d(-0.4, 0, 0),
                                   Eigen::Vector3d(0, 0.3, 0), Eigen::Vector3d(0, -0.3, 0)})
    s.neighbors.push_back(plane.Render(cam, PoseAt(c), nullptr));
  return s;
}

struct Score {
  double within_1pct = 0;  // share of valid pixels within 1% of the true depth
  double completeness = 0;  // share of pixels with depth
};

Score Evaluate(const StereoResult& r, const FloatImage& truth) {
  int valid = 0, good = 0;
  for (size_t i = 0; i < truth.data.size(); ++i) {
    if (r.depth.data[i] <= 0) continue;
    ++valid;
    if (std::abs(r.depth.data[i] - truth.data[i]) <= 0.01 * truth.data[i]) ++good;
  }
  const Score score{valid ? double(good) / valid : 0.0, double(valid) / double(truth.data.size())};
  std::printf("[ figures  ] %.1f%% of valid pixels within 1%% of the true depth, %.1f%% valid\n",
              100 * score.within_1pct, 100 * score.completeness);
  return score;
}

ViewDepthRange Range(double near, double far) {
  ViewDepthRange r;
  r.min_depth = near;
  r.max_depth = far;
  return r;
}

TEST(PlaneSweep, RecoversFrontoParallelPlane) {
  const Scene s = RenderScene(TexturedPlane::Make({0, 0, 1}, {0, 0, 5}, 7));
  PlaneSweepOptions o;
  o.best_k = 2;
  const StereoResult r = ComputeDepthMap(s.ref, s.neighbors, Range(3, 9), std::nullopt, o);
  const Score score = Evaluate(r, s.truth);
  // Tolerance: 95% of the valid pixels within 1% of the true depth, 90% of all pixels valid.
  EXPECT_GE(score.within_1pct, 0.95);
  EXPECT_GE(score.completeness, 0.9);
  EXPECT_EQ(r.num_valid_px, static_cast<int>(score.completeness * s.truth.data.size() + 0.5));
}

TEST(PlaneSweep, RecoversSlantedPlane) {
  const double a = 30.0 * M_PI / 180.0;
  const Scene s = RenderScene(TexturedPlane::Make({std::sin(a), 0, std::cos(a)}, {0, 0, 5}, 11));
  PlaneSweepOptions o;
  o.best_k = 2;
  const StereoResult r = ComputeDepthMap(s.ref, s.neighbors, Range(3, 9), std::nullopt, o);
  const Score score = Evaluate(r, s.truth);
  EXPECT_GE(score.within_1pct, 0.95);
  EXPECT_GE(score.completeness, 0.9);
}

TEST(PlaneSweep, GroundSweepRecoversGroundPlane) {
  // Cameras 1.5 m above a ground plane, looking forward and 35 deg down;
  // up = -y of the world... here the world's up is +z: ground z = 0.
  const Camera cam = TestCamera();
  const TexturedPlane ground = TexturedPlane::Make({0, 0, 1}, {0, 0, 0}, 5);
  auto pose = [](const Eigen::Vector3d& c) {
    // x right, y down, z forward: forward = (0, cos, -sin), pitched 35 deg down.
    const double p = 35.0 * M_PI / 180.0;
    Eigen::Matrix3d world_from_cam;
    world_from_cam.col(0) = Eigen::Vector3d(1, 0, 0);
    world_from_cam.col(2) = Eigen::Vector3d(0, std::cos(p), -std::sin(p));
    world_from_cam.col(1) = world_from_cam.col(2).cross(world_from_cam.col(0));
    const Eigen::Matrix3d r = world_from_cam.transpose();
    return Rigid3d::FromRt(r, -r * c);
  };
  FloatImage truth;
  const StereoView ref = ground.Render(cam, pose({0, 0, 1.5}), &truth);
  std::vector<StereoView> nbrs;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0.3, 0, 1.5), Eigen::Vector3d(-0.3, 0, 1.5),
                                   Eigen::Vector3d(0, 0.4, 1.5), Eigen::Vector3d(0, -0.4, 1.5)})
    nbrs.push_back(ground.Render(cam, pose(c), nullptr));
  PlaneSweepOptions o;
  o.best_k = 2;
  o.sweep_fronto_parallel = false;
  ViewDepthRange range = Range(1.0, 30.0);
  range.has_ground = true;
  range.min_height = 0.5;
  range.max_height = 2.5;
  const StereoResult r = ComputeDepthMap(ref, nbrs, range, Eigen::Vector3d::UnitZ(), o);
  const Score score = Evaluate(r, truth);
  EXPECT_GE(score.within_1pct, 0.95);
  EXPECT_GE(score.completeness, 0.9);
}

TEST(PlaneSweep, SameResultForAnyThreadCount) {
  const Scene s = RenderScene(TexturedPlane::Make({0.2, 0.1, 1}, {0, 0, 5}, 3));
  PlaneSweepOptions o;
  o.num_planes = 48;
  StereoResult one, many;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = ComputeDepthMap(s.ref, s.neighbors, Range(3, 9), std::nullopt, o);
  }
  many = ComputeDepthMap(s.ref, s.neighbors, Range(3, 9), std::nullopt, o);
  EXPECT_EQ(one.depth.data, many.depth.data);
  EXPECT_EQ(one.confidence.data, many.confidence.data);
}

TEST(PlaneSweep, RejectsBadInputs) {
  const Scene s = RenderScene(TexturedPlane::Make({0, 0, 1}, {0, 0, 5}, 7));
  PlaneSweepOptions o;
  EXPECT_THROW(ComputeDepthMap(s.ref, {}, Range(3, 9), std::nullopt, o), ValueError);
  EXPECT_THROW(ComputeDepthMap(s.ref, s.neighbors, Range(9, 3), std::nullopt, o), ValueError);
  StereoView distorted = s.ref;
  distorted.camera = Camera::Create(CameraModel::kSimpleRadial, 240, 180, {220, 120, 90, 0.1});
  EXPECT_THROW(ComputeDepthMap(distorted, s.neighbors, Range(3, 9), std::nullopt, o), ValueError);
  o.window_px = 4;
  try {
    ComputeDepthMap(s.ref, s.neighbors, Range(3, 9), std::nullopt, o);
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("window_px"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semrec
