#include "mvs/sfm/scene_frame.h"

#include <functional>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A street-like scene in a "true" frame with +z up (ground z = 0, a facade at
// y = 8), then moved by a random rotation and translation: what SfM gives.
struct Scene {
  Dataset dataset;
  Eigen::Vector3d true_up_input;  // +z of the true frame, in the input frame
  double unit_per_m;              // input units per metre
};

Scene MakeScene(bool with_ground, double camera_tilt_deg) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Quaterniond r_in(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.8, 0.5).normalized()));
  const Eigen::Vector3d t_in(4.0, -2.0, 7.0);
  const double s = 0.37;  // input units per metre
  auto to_input = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return s * (r_in * x) + t_in; };
  Scene scene;
  scene.true_up_input = r_in * Eigen::Vector3d::UnitZ();
  scene.unit_per_m = s;
  Dataset& d = scene.dataset;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 640, 480, {500, 500, 320, 240});
  for (int i = 0; i < 20; ++i) {
    // Cameras 1.5 m above the ground driving along x, looking along +y, each
    // pitched and rolled by up to camera_tilt_deg.
    const Eigen::Vector3d centre(0.5 * i, 0.0, 1.5);
    const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(camera_tilt_deg * kDeg * u(rng), Eigen::Vector3d::UnitX()) *
                                  Eigen::AngleAxisd(camera_tilt_deg * kDeg * u(rng), Eigen::Vector3d::UnitY()))
                                     .toRotationMatrix();
    Eigen::Matrix3d world_from_cam;  // columns: camera x (right), y (down), z (forward)
    world_from_cam.col(0) = Eigen::Vector3d(1, 0, 0);
    world_from_cam.col(1) = Eigen::Vector3d(0, 0, -1);
    world_from_cam.col(2) = Eigen::Vector3d(0, 1, 0);
    world_from_cam = tilt * world_from_cam;
    const Eigen::Matrix3d in_from_cam = r_in.toRotationMatrix() * world_from_cam;
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = fmt::format("f{}.png", i);
    v.camera_id = 1;
    v.cam_from_world = Rigid3d::FromRt(in_from_cam.transpose(), -in_from_cam.transpose() * to_input(centre));
    d.views.push_back(v);
  }
  std::uint64_t id = 1;
  auto add = [&](const Eigen::Vector3d& x) {
    SparsePoint p;
    p.id = id++;
    p.xyz = to_input(x);
    d.points.push_back(p);
  };
  for (int i = 0; i < 1500; ++i) add({5 + 6 * u(rng), 8.0 + 0.02 * u(rng), 3 + 3 * u(rng)});  // facade
  if (with_ground)
    for (int i = 0; i < 800; ++i) add({5 + 6 * u(rng), 4 + 4 * u(rng), 0.01 * u(rng)});  // road
  for (int i = 0; i < 200; ++i) add({5 + 6 * u(rng), 4 + 4 * u(rng), 3 + 3 * u(rng)});  // clutter
  for (int i = 0; i < 10; ++i) add({500 * u(rng), 500 * u(rng), 500 * u(rng)});          // gross outliers
  return scene;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

TEST(SceneFrame, GroundPlaneGivesUpMoreExactlyThanTiltedCameras) {
  const Scene scene = MakeScene(/*with_ground=*/true, /*camera_tilt_deg=*/8.0);
  SceneFrameOptions o;
  o.camera_height_m = 1.5;
  const SceneFrame f = EstimateSceneFrame(scene.dataset, o);
  EXPECT_EQ(f.up_method, "ground-plane");
  EXPECT_LT(AngleDeg(f.up_input, scene.true_up_input), 0.5);
  EXPECT_GT(f.ground_support, 0.2);
  EXPECT_NEAR(f.scale_m_per_unit, 1.0 / scene.unit_per_m, 0.02 / scene.unit_per_m);
  EXPECT_TRUE(f.scale_known);
}

TEST(SceneFrame, WithoutGroundTheCameraAxesAreUsed) {
  const Scene scene = MakeScene(/*with_ground=*/false, /*camera_tilt_deg=*/2.0);
  const SceneFrame f = EstimateSceneFrame(scene.dataset, SceneFrameOptions{});
  EXPECT_EQ(f.up_method, "camera-axes");  // the facade is vertical: not a ground candidate
  EXPECT_LT(AngleDeg(f.up_input, scene.true_up_input), 2.0);
}

TEST(SceneFrame, AlignedDatasetHasUpAlongZAndTheSameImages) {
  const Scene scene = MakeScene(true, 5.0);
  Dataset aligned = scene.dataset;
  const SceneFrame f = EstimateSceneFrame(aligned, SceneFrameOptions{});
  ApplySceneFrame(f, &aligned);
  ASSERT_TRUE(aligned.up.has_value());
  EXPECT_LT(AngleDeg(*aligned.up, Eigen::Vector3d::UnitZ()), 1e-9);
  const Camera& cam = aligned.cameras.at(1);
  for (std::size_t i = 0; i < 50; ++i) {
    const Eigen::Vector3d before = scene.dataset.views[3].cam_from_world * scene.dataset.points[i].xyz;
    const Eigen::Vector3d after = aligned.views[3].cam_from_world * aligned.points[i].xyz;
    EXPECT_LT((cam.Project(before) - cam.Project(after)).norm(), 1e-6);
    EXPECT_NEAR(before.z(), after.z(), 1e-9);  // depths are unchanged by a rigid motion
  }
  // Ground at z = 0, so the road points lie on it (in input units).
  for (std::size_t i = 1500; i < 2300; i += 37) EXPECT_NEAR(aligned.points[i].xyz.z(), 0.0, 0.02 * scene.unit_per_m);
}

TEST(SceneFrame, RoiIsRobustToOutliersAndHasMargins) {
  const Scene scene = MakeScene(true, 3.0);
  Dataset aligned = scene.dataset;
  SceneFrameOptions o;
  o.roi_margin = 0.1;
  ApplySceneFrame(EstimateSceneFrame(aligned, o), &aligned);
  const Eigen::AlignedBox3d& roi = aligned.roi;
  ASSERT_FALSE(roi.isEmpty());
  // The scene spans 12 m x 8 m x 6 m (true frame); 500 m outliers must not
  // inflate it. Sizes in metres: percentiles trim ~2% per side, margins add 10%.
  const Eigen::Vector3d size_m = roi.sizes() / scene.unit_per_m;
  EXPECT_GT(size_m.maxCoeff(), 11.0);
  EXPECT_LT(size_m.maxCoeff(), 16.0);
  EXPECT_GT(size_m.z(), 5.0);
  EXPECT_LT(size_m.z(), 8.0);
  EXPECT_LE(roi.min().z(), 0.0);  // reaches below the ground
}

TEST(SceneFrame, GivenUpAndRoiWin) {
  const Scene scene = MakeScene(true, 3.0);
  SceneFrameOptions o;
  o.up = Eigen::Vector3d(0, 0, 2);
  o.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  o.align_up = false;
  const SceneFrame f = EstimateSceneFrame(scene.dataset, o);
  EXPECT_EQ(f.up_method, "given");
  EXPECT_LT(AngleDeg(f.up_input, Eigen::Vector3d::UnitZ()), 1e-12);
  EXPECT_TRUE(f.roi.isApprox(o.roi));
  EXPECT_TRUE(f.aligned_from_input.translation.isZero());
}

TEST(SceneFrame, BadOptionsAndEmptyDatasetsAreRejected) {
  SceneFrameOptions o;
  o.roi_percentile = 60;
  std::string why;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("roi_percentile = 60"), std::string::npos) << why;
  EXPECT_THROW(EstimateSceneFrame(MakeScene(true, 1).dataset, o), ValueError);
  EXPECT_THROW(EstimateSceneFrame(Dataset{}, SceneFrameOptions{}), ValueError);
}

// scene_frame.json is written by SceneFrame::ToJson and read back for the
// transform that maps input poses into the workspace (semrec eval --views-frame).
TEST(SceneFrame, AlignedFromInputRoundTripsThroughJson) {
  const SceneFrame f = EstimateSceneFrame(MakeScene(true, 1).dataset, SceneFrameOptions{});
  testing::ScratchDir dir;
  WriteTextFileAtomically(dir / "scene_frame.json", f.ToJson().dump(2));
  const Rigid3d back = ReadAlignedFromInput(dir / "scene_frame.json");
  const Eigen::Vector3d x(1.5, -2.0, 0.25);
  EXPECT_LT((back * x - f.aligned_from_input * x).norm(), 1e-9);
}

TEST(SceneFrame, WholeFrameRoundTripsThroughJson) {
  for (const bool ground : {true, false}) {
    SceneFrameOptions o;
    const SceneFrame f = EstimateSceneFrame(MakeScene(ground, 1).dataset, o);
    ASSERT_EQ(f.ground_input.has_value(), ground);
    testing::ScratchDir dir;
    WriteSceneFrame(f, dir / "scene_frame.json");
    const SceneFrame back = ReadSceneFrame(dir / "scene_frame.json");
    EXPECT_LT((back.up_input - f.up_input).norm(), 1e-12);
    EXPECT_LT((back.camera_up_input - f.camera_up_input).norm(), 1e-12);
    EXPECT_EQ(back.up_method, f.up_method);
    ASSERT_EQ(back.ground_input.has_value(), ground);
    if (ground) {
      EXPECT_LT((*back.ground_input - *f.ground_input).norm(), 1e-12);
    }
    EXPECT_EQ(back.ground_support, f.ground_support);
    const Eigen::Vector3d x(1.5, -2.0, 0.25);
    EXPECT_LT((back.aligned_from_input * x - f.aligned_from_input * x).norm(), 1e-9);
    EXPECT_LT((back.roi.min() - f.roi.min()).norm(), 1e-12);
    EXPECT_LT((back.roi.max() - f.roi.max()).norm(), 1e-12);
    EXPECT_EQ(back.scale_m_per_unit, f.scale_m_per_unit);
    EXPECT_EQ(back.scale_known, f.scale_known);
  }
  SceneFrame empty;  // no ground, no region
  empty.up_method = "given";
  testing::ScratchDir dir;
  WriteSceneFrame(empty, dir / "f.json");
  const SceneFrame back = ReadSceneFrame(dir / "f.json");
  EXPECT_FALSE(back.ground_input.has_value());
  EXPECT_TRUE(back.roi.isEmpty());
}

// The region a photo workspace recomputes when only --roi options change is
// the one the frame estimate gives, from the points already aligned.
TEST(SceneFrame, RegionOfAlignedPointsIsTheEstimatesRegion) {
  for (const bool ground : {true, false}) {
    const Dataset input = MakeScene(ground, 1).dataset;
    SceneFrameOptions o;
    o.roi_percentile = 5;
    o.roi_margin = 0.2;
    const SceneFrame f = EstimateSceneFrame(input, o);
    std::vector<Eigen::Vector3d> aligned;
    for (const SparsePoint& p : input.points) aligned.push_back(f.aligned_from_input * p.xyz);
    const Eigen::AlignedBox3d roi = RegionOfInterest(aligned, o, f.ground_input.has_value());
    EXPECT_LT((roi.min() - f.roi.min()).norm(), 1e-9) << ground;
    EXPECT_LT((roi.max() - f.roi.max()).norm(), 1e-9) << ground;
    if (ground) {
      EXPECT_LT(roi.min().z(), 0.0);  // the ground (z = 0) stays inside
    }
  }
  SceneFrameOptions given;
  given.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(RegionOfInterest({}, given, false).isApprox(given.roi));
  EXPECT_TRUE(RegionOfInterest({}, SceneFrameOptions{}, true).isEmpty());
}

TEST(SceneFrame, BadWholeFramesNameTheKey) {
  const SceneFrame f = EstimateSceneFrame(MakeScene(true, 1).dataset, SceneFrameOptions{});
  testing::ScratchDir dir;
  auto expect_error = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& expected) {
    nlohmann::json j = f.ToJson();
    edit(j);
    WriteTextFileAtomically(dir / "f.json", j.dump());
    try {
      ReadSceneFrame(dir / "f.json");
      ADD_FAILURE() << "no error for " << j.dump();
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("f.json"), std::string::npos) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  };
  expect_error([](nlohmann::json& j) { j.erase("up_input"); }, "up_input must be an array of 3");
  expect_error([](nlohmann::json& j) { j.erase("ground_input"); }, "ground_input is missing");
  expect_error([](nlohmann::json& j) { j["ground_input"] = {1, 2}; }, "ground_input must be an array of 4");
  expect_error([](nlohmann::json& j) { j["up_method"] = 3; }, "up_method must be a string");
  expect_error([](nlohmann::json& j) { j["roi"]["min"] = {9, 9, 9}; }, "roi.min (9, 9, 9) is not below");
  expect_error([](nlohmann::json& j) { j["roi"].erase("max"); }, "roi.max must be an array of 3");
  expect_error([](nlohmann::json& j) { j["scale_m_per_unit"] = 0; }, "scale_m_per_unit = 0 must be > 0");
  expect_error([](nlohmann::json& j) { j["scale_known"] = "yes"; }, "scale_known must be true or false");
  expect_error([](nlohmann::json& j) { j["aligned_from_input"]["qvec"] = {2, 0, 0, 0}; }, "norm 2");

  // Files from before scale_known: a scale other than 1 is known, 1 is not.
  for (const double scale : {1.0, 0.25}) {
    nlohmann::json j = f.ToJson();
    j.erase("scale_known");
    j["scale_m_per_unit"] = scale;
    WriteTextFileAtomically(dir / "old.json", j.dump());
    EXPECT_EQ(ReadSceneFrame(dir / "old.json").scale_known, scale != 1.0) << scale;
  }
}

TEST(SceneFrame, BadSceneFrameFilesNameTheFileAndTheKey) {
  testing::ScratchDir dir;
  auto expect_error = [&](const std::string& text, const std::string& expected) {
    WriteTextFileAtomically(dir / "f.json", text);
    try {
      ReadAlignedFromInput(dir / "f.json");
      ADD_FAILURE() << "no error for " << text;
    } catch (const FormatError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("f.json"), std::string::npos) << what;
      EXPECT_NE(what.find(expected), std::string::npos) << what;
    }
  };
  expect_error("{", "not valid JSON");
  expect_error("[1,2]", "aligned_from_input.qvec");
  expect_error(R"({"aligned_from_input":{"qvec":[1,0,0],"tvec":[0,0,0]}})", "array of 4");
  expect_error(R"({"aligned_from_input":{"qvec":[1,0,0,0],"tvec":[0,"a",0]}})", "\"a\"");
  expect_error(R"({"aligned_from_input":{"qvec":[2,0,0,0],"tvec":[0,0,0]}})", "norm 2");
  EXPECT_THROW(ReadAlignedFromInput(dir / "missing.json"), IoError);
}

// Cameras along y from 0 to 10 at x = z = 0 (image ids 1..11), a block of
// points seen by many of them, and whatever the test adds.
struct TrackScene {
  Dataset dataset;
  std::uint64_t next_id = 1;
  TrackScene() {
    for (int i = 0; i <= 10; ++i) {
      View v;
      v.image_id = static_cast<std::uint32_t>(i + 1);
      v.name = fmt::format("{}.png", i);
      v.cam_from_world = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, -i, 0));  // centre (0, i, 0)
      dataset.views.push_back(v);
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> x(-3, 3), y(2, 12), z(0, 4);
    for (int k = 0; k < 400; ++k) Add({x(rng), y(rng), z(rng)}, 8);
  }
  // A point seen by the first `views` cameras.
  void Add(const Eigen::Vector3d& xyz, int views) {
    SparsePoint p;
    p.id = next_id++;
    p.xyz = xyz;
    for (int i = 0; i < views; ++i) p.track.push_back({static_cast<std::uint32_t>(i + 1), 0});
    dataset.points.push_back(p);
  }
};

// min/max of `pts` grown by `margin` of the size on every side.
Eigen::AlignedBox3d Grown(const std::vector<Eigen::Vector3d>& pts, double margin) {
  Eigen::AlignedBox3d box;
  for (const auto& p : pts) box.extend(p);
  const Eigen::Vector3d m = margin * box.sizes();
  return Eigen::AlignedBox3d(box.min() - m, box.max() + m);
}

TEST(SceneFrame, TrackedPointsBoundTheRegionByTheirWholeExtent) {
  TrackScene t;
  std::vector<Eigen::Vector3d> tracked;
  for (const SparsePoint& p : t.dataset.points) tracked.push_back(p.xyz);
  // The far street: a thin tail of well-seen points out to y = 40, 2 % of them.
  for (int k = 0; k < 8; ++k) {
    t.Add({0.5 * k - 2, 14.0 + 3.5 * k, 6.0 + 0.25 * k}, 6);
    tracked.push_back(t.dataset.points.back().xyz);
  }
  // Outliers of short tracks, far off on every side (1.4 % of the points).
  for (int k = 0; k < 6; ++k) t.Add({k % 2 ? 60.0 : -60.0, 5.0 + k, k % 3 ? 30.0 : -30.0}, 2);
  // Long tracks that are few views: one image five times, or images that are no view here.
  t.Add({20, 20, 20}, 1);
  t.dataset.points.back().track.assign(5, {1, 0});
  t.Add({-20, -5, -20}, 2);
  for (std::uint32_t id = 50; id < 55; ++id) t.dataset.points.back().track.push_back({id, 0});
  SceneFrameOptions o;
  const Eigen::AlignedBox3d roi = RegionOfInterest(t.dataset, Rigid3d(), o, false);
  const Eigen::AlignedBox3d expected = Grown(tracked, o.roi_margin);
  EXPECT_LT((roi.min() - expected.min()).norm(), 1e-9) << roi.min().transpose();
  EXPECT_LT((roi.max() - expected.max()).norm(), 1e-9) << roi.max().transpose();
  EXPECT_GT(roi.max().y(), 40.0);  // the tail is in

  // Reflections under a ground plane, seen by many views: the extent keeps
  // them, the floor above a ground plane does not.
  TrackScene below = t;
  for (int k = 0; k < 5; ++k) below.Add({0.3 * k, 6.0, -3.0 - 0.1 * k}, 7);
  EXPECT_LT(RegionOfInterest(below.dataset, Rigid3d(), o, false).min().z(), -3.4);
  const Eigen::AlignedBox3d grounded = RegionOfInterest(below.dataset, Rigid3d(), o, true);
  EXPECT_GT(grounded.min().z(), -1.5) << grounded.min().transpose();
  EXPECT_LT(grounded.min().z(), 0.0);  // the ground itself stays inside
  EXPECT_LT((grounded.max() - RegionOfInterest(below.dataset, Rigid3d(), o, false).max()).norm(), 1.0);

  // Off: the percentiles of all points cut the tail (and trim the outliers).
  SceneFrameOptions off = o;
  off.roi_min_views = 0;
  const Eigen::AlignedBox3d cut = RegionOfInterest(t.dataset, Rigid3d(), off, false);
  EXPECT_LT(cut.max().y(), 25.0);
  EXPECT_LT(cut.max().x(), 10.0);
  // The box moves with the frame it is asked in.
  const Rigid3d shift(Eigen::Quaterniond::Identity(), Eigen::Vector3d(1, 2, 3));
  const Eigen::AlignedBox3d shifted = RegionOfInterest(t.dataset, shift, o, false);
  EXPECT_LT((shifted.min() - expected.min() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-9);
}

TEST(SceneFrame, FarPointsSeenByManyViewsDoNotStretchTheRegion) {
  TrackScene t;
  std::vector<Eigen::Vector3d> near;
  for (const SparsePoint& p : t.dataset.points) near.push_back(p.xyz);
  // A hill 600 m away that every camera sees: 60 median observation distances.
  for (int k = 0; k < 40; ++k) t.Add({0.5 * k, 600.0, 20.0 + k}, 11);
  SceneFrameOptions o;
  const Eigen::AlignedBox3d roi = RegionOfInterest(t.dataset, Rigid3d(), o, false);
  const Eigen::AlignedBox3d expected = Grown(near, o.roi_margin);
  EXPECT_LT((roi.max() - expected.max()).norm(), 1e-9) << roi.max().transpose();
  o.roi_max_reach = 1000;  // allowed that far, the hill is in
  EXPECT_GT(RegionOfInterest(t.dataset, Rigid3d(), o, false).max().y(), 600.0);
}

TEST(SceneFrame, FewTrackedPointsFallBackToThePercentiles) {
  TrackScene t;
  for (SparsePoint& p : t.dataset.points) p.track.resize(p.id <= 19 ? 8 : 2);  // 19 points seen by 8 views
  std::vector<Eigen::Vector3d> all;
  for (const SparsePoint& p : t.dataset.points) all.push_back(p.xyz);
  SceneFrameOptions o;
  const Eigen::AlignedBox3d roi = RegionOfInterest(t.dataset, Rigid3d(), o, true);
  const Eigen::AlignedBox3d percentiles = RegionOfInterest(all, o, true);
  EXPECT_TRUE(roi.isApprox(percentiles)) << roi.min().transpose() << " / " << percentiles.min().transpose();
  for (SparsePoint& p : t.dataset.points) p.track.clear();  // no tracks at all
  EXPECT_TRUE(RegionOfInterest(t.dataset, Rigid3d(), o, true).isApprox(percentiles));
  o.roi_min_views = -1;
  std::string why;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("roi_min_views = -1"), std::string::npos) << why;
  o.roi_min_views = 5;
  o.roi_max_reach = 0;
  EXPECT_FALSE(o.Check(&why));
  EXPECT_NE(why.find("roi_max_reach = 0"), std::string::npos) << why;
}

}  // namespace
}  // namespace semrec
