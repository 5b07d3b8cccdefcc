// Neighbour scores from shared sparse points and triangulation angles, the
// frustum fallback, and per-view depth ranges.
#include "mvs/stereo/view_selection.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

// Views along the x axis, all looking along +z.
Dataset LineOfViews(const std::vector<double>& xs) {
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 100, 80, {100, 100, 50, 40});
  for (size_t i = 0; i < xs.size(); ++i) {
    View v;
    v.image_id = static_cast<std::uint32_t>(i + 1);
    v.name = fmt::format("v{}.png", i);
    v.camera_id = 1;
    v.cam_from_world = Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-xs[i], 0, 0));
    d.views.push_back(v);
  }
  return d;
}

void AddPoints(Dataset* d, int count, std::vector<std::uint32_t> image_ids, double z) {
  for (int i = 0; i < count; ++i) {
    SparsePoint p;
    p.id = d->points.size() + 1;
    p.xyz = Eigen::Vector3d(0.01 * i, 0, z);
    for (std::uint32_t id : image_ids) p.track.push_back({id, 0});
    d->points.push_back(p);
  }
}

TEST(ScoreNeighbors, SharedPointsWeightedByTriangulationAngle) {
  Dataset d = LineOfViews({0.0, 0.5, 2.0, 20.0});
  AddPoints(&d, 30, {1, 2}, 10.0);  // view 1: baseline 0.5 at 10 m, about 2.9 deg
  AddPoints(&d, 10, {1, 3}, 10.0);  // view 2: about 11 deg, full weight
  AddPoints(&d, 50, {1, 4}, 10.0);  // view 3: about 63 deg > 40: no weight
  PlaneSweepOptions o;
  const std::vector<NeighborScore> s = ScoreNeighbors(d, 0, o);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].view, 1);
  EXPECT_EQ(s[0].shared_points, 30);
  // Independent expectation: sum of min(1, angle / 4 deg) over the 30 points.
  double expected = 0;
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d x(0.01 * i, 0, 10);
    const double a = std::acos(x.normalized().dot((x - Eigen::Vector3d(0.5, 0, 0)).normalized()));
    expected += std::min(1.0, a * 180 / M_PI / 4.0);
  }
  EXPECT_NEAR(s[0].score, expected, 1e-9);
  EXPECT_EQ(s[1].view, 2);
  EXPECT_NEAR(s[1].score, 10.0, 1e-9);
  o.num_neighbors = 1;
  EXPECT_EQ(SelectNeighbors(d, 0, o), std::vector<int>({1}));
}

TEST(ScoreNeighbors, FallbackWithoutPointsUsesFrustumOverlap) {
  Dataset d = LineOfViews({0.0, 1.0, 3.0, 400.0});
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-10, -10, 5), Eigen::Vector3d(10, 10, 30));
  // A view at the reference's place looking backwards sees none of its frustum.
  View back = d.views[1];
  back.image_id = 9;
  back.cam_from_world = Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY())),
                                Eigen::Vector3d::Zero());
  d.views.push_back(back);
  PlaneSweepOptions o;
  const std::vector<NeighborScore> s = ScoreNeighbors(d, 0, o);
  ASSERT_EQ(s.size(), 2u);  // views 1 and 2; 3 sees nothing of it, 4 looks away
  EXPECT_EQ(s[0].shared_points, 0);
  // View 1 (1 m away) sees more of the near samples than view 2 (3 m away).
  EXPECT_EQ(s[0].view, 1);
  EXPECT_EQ(s[1].view, 2);
  EXPECT_GT(s[1].score, 0.0);
  EXPECT_LE(s[0].score, 75.0);  // at most one per sample
}

TEST(ComputeViewDepthRange, PercentilesOfVisiblePointsWithMargin) {
  Dataset d = LineOfViews({0.0, 1.0});
  for (int i = 1; i <= 100; ++i) AddPoints(&d, 1, {1, 2}, static_cast<double>(i));
  PlaneSweepOptions o;
  const ViewDepthRange r = ComputeViewDepthRange(d, 0, o);
  EXPECT_EQ(r.source, "sparse");
  EXPECT_NEAR(r.min_depth, 3.0 / 1.25, 1e-9);   // 2nd percentile of 1..100 (index 2)
  EXPECT_NEAR(r.max_depth, 99.0 * 1.25, 1e-9);  // 98th percentile (index 98)
  EXPECT_FALSE(r.has_ground);                   // up unknown
  o.min_depth_m = 2;
  o.max_depth_m = 8;
  d.scale_m_per_unit = 2.0;  // metres -> world units
  const ViewDepthRange m = ComputeViewDepthRange(d, 0, o);
  EXPECT_EQ(m.source, "options");
  EXPECT_DOUBLE_EQ(m.min_depth, 1.0);
  EXPECT_DOUBLE_EQ(m.max_depth, 4.0);
}

TEST(ComputeViewDepthRange, RoiAndGroundHeights) {
  Dataset d = LineOfViews({0.0});
  // World up = -y (camera y points down); camera at height 2 above the ROI's floor.
  d.up = Eigen::Vector3d(0, -1, 0);
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -1, 4), Eigen::Vector3d(5, 2, 20));
  const ViewDepthRange r = ComputeViewDepthRange(d, 0, PlaneSweepOptions{});
  EXPECT_EQ(r.source, "roi");
  EXPECT_DOUBLE_EQ(r.max_depth, 20.0);
  EXPECT_DOUBLE_EQ(r.min_depth, 4.0);
  ASSERT_TRUE(r.has_ground);
  EXPECT_DOUBLE_EQ(r.max_height, 2.0);         // floor y = 2 is 2 below the camera
  EXPECT_DOUBLE_EQ(r.min_height, 0.05 * 2.0);  // the ceiling is above: clamped
  Dataset none = LineOfViews({0.0});
  try {
    ComputeViewDepthRange(none, 0, PlaneSweepOptions{});
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("v0.png"), std::string::npos) << e.what();
  }
}

// Which datasets' depth maps depend on their region: those with a view whose
// range (or ground heights) falls back to the ROI's corners.
TEST(DepthRangesUseRoi, OnlyWhenAViewFallsBackToTheRegion) {
  Dataset d = LineOfViews({0.0, 1.0});
  d.roi = Eigen::AlignedBox3d(Eigen::Vector3d(-5, -1, 4), Eigen::Vector3d(5, 2, 20));
  PlaneSweepOptions o;
  for (int i = 1; i <= 100; ++i) AddPoints(&d, 1, {1, 2}, static_cast<double>(i));
  EXPECT_FALSE(ComputeViewDepthRange(d, 0, o).used_roi);
  EXPECT_FALSE(DepthRangesUseRoi(d, o));  // both views see enough points
  d.up = Eigen::Vector3d(0, -1, 0);       // points at y = 0, the cameras' height: no heights
  EXPECT_TRUE(ComputeViewDepthRange(d, 0, o).used_roi);
  EXPECT_EQ(ComputeViewDepthRange(d, 0, o).source, "sparse");  // the range itself does not
  EXPECT_TRUE(DepthRangesUseRoi(d, o));
  PlaneSweepOptions fronto = o;  // no ground sweep: the heights do not matter
  fronto.sweep_ground = false;
  EXPECT_FALSE(DepthRangesUseRoi(d, fronto));
  d.up.reset();
  Dataset few = d;
  few.points.resize(static_cast<size_t>(o.min_sparse_points) - 1);  // both views fall back
  EXPECT_TRUE(DepthRangesUseRoi(few, o));
  o.min_depth_m = 2;  // a manual range: the region no longer matters
  o.max_depth_m = 8;
  EXPECT_FALSE(DepthRangesUseRoi(few, o));
  Dataset nothing = LineOfViews({0.0});  // no range at all: the stereo must run and report it
  EXPECT_TRUE(DepthRangesUseRoi(nothing, PlaneSweepOptions{}));
}

}  // namespace
}  // namespace semrec
