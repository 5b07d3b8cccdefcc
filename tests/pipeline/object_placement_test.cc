// Placing an object shape prior in a reconstruction grid: pose parsing, the
// pose matrix, and which voxels get which polytope (against the prior's own
// grid and lookup, mapped by the inverse pose computed here).
#include "pipeline/object_placement.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "pipeline/memory_estimate.h"
#include "priors/object_prior_io.h"
#include "priors/object_prior_lookup.h"
#include "tests/priors/object_prior_test_util.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

TEST(ObjectPose, ParsesFourOrFiveNumbers) {
  ObjectPose p = ParseObjectPose("1.5,-2,0.25,90");
  EXPECT_EQ(p.center_m, Eigen::Vector3d(1.5, -2, 0.25));
  EXPECT_EQ(p.yaw_deg, 90);
  EXPECT_EQ(p.scale, 1.0);
  EXPECT_EQ(ParseObjectPose("0,0,0,0,2.5").scale, 2.5);
  auto message = [](const std::string& text) {
    try {
      ParseObjectPose(text);
    } catch (const ValueError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("1,2,x,0").find("'x' is not a finite number"), std::string::npos);
  EXPECT_NE(message("1,2,3").find("has 3 numbers"), std::string::npos);
  EXPECT_NE(message("1,2,3,0,-1").find("scale -1"), std::string::npos);
  EXPECT_NE(message("1,2,3,nan").find("'nan'"), std::string::npos);
  EXPECT_NE(message("1,2,3,4 5").find("'4 5'"), std::string::npos);
}

TEST(ObjectPose, WorldFromReferenceTurnsAboutTheUpAxis) {
  ObjectPose p;
  p.center_m = {10, 20, 3};
  p.yaw_deg = 90;
  p.scale = 2;
  const Eigen::Matrix4d m = p.WorldFromReference(2);
  const Eigen::Vector4d x = m * Eigen::Vector4d(1, 0, 0, 1), z = m * Eigen::Vector4d(0, 0, 1, 1);
  EXPECT_LT((x.head<3>() - Eigen::Vector3d(10, 22, 3)).norm(), 1e-12);  // +x → +y, doubled
  EXPECT_LT((z.head<3>() - Eigen::Vector3d(10, 20, 5)).norm(), 1e-12);
  // y-up dataset: reference z goes to world y, reference x (yaw 0) to world z.
  p.yaw_deg = 0;
  const Eigen::Matrix4d y_up = p.WorldFromReference(1);
  EXPECT_LT(((y_up * Eigen::Vector4d(0, 0, 1, 1)).head<3>() - Eigen::Vector3d(10, 22, 3)).norm(), 1e-12);
  EXPECT_LT(((y_up * Eigen::Vector4d(1, 0, 0, 1)).head<3>() - Eigen::Vector3d(10, 20, 5)).norm(), 1e-12);
  EXPECT_NEAR((y_up.topLeftCorner<3, 3>().determinant()), 8.0, 1e-12);
}

// A car-sized ellipsoid's prior: 42 directions, 0.2 m voxels, z up.
ObjectPrior EllipsoidPrior() {
  ObjectPriorOptions o;
  o.object_label = "car";
  o.directions_level = 1;
  o.voxel_size_m = 0.2;
  o.reference_extent_m = 3.0;
  o.mesh_up_axis = 2;
  return TrainObjectPrior({{"e", testing::UvEllipsoid({1.5, 0.8, 0.6}, 16)}}, o);
}

TEST(ObjectPlacement, VoxelsInThePriorVolumeGetItsPolytopes) {
  const ObjectPrior prior = EllipsoidPrior();
  testing::ScratchDir dir;
  SaveObjectPrior(dir / "p.vdb", prior);
  ObjectPose pose;
  pose.center_m = {6.1, 4.3, 1.0};
  pose.yaw_deg = 30;
  const ObjectPlacement place = ObjectPlacement::Load(dir / "p.vdb", pose, 2.0);

  GridSpec spec;
  spec.voxel_size_m = 0.25;
  spec.dims = {48, 36, 16};
  LabelingProblem problem(3, PriorSet(3, WulffPrior{{WulffShape::Ball(0.5)}}));
  problem.AddBox({0, 0, 0}, {48, 36, 16});
  const std::int64_t n = place.AddTo(spec, 2, {0}, &problem);

  // Independent: the reference point by the inverse pose written out here.
  const double yaw = 30 * M_PI / 180;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const ObjectPriorLookup lookup(prior, pose.WorldFromReference(2));
  std::int64_t expected = 0;
  int checked = 0;
  std::vector<double> d(prior.num_directions());
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 36; ++y)
      for (int x = 0; x < 48; ++x) {
        const Eigen::Vector3d world = spec.VoxelCenter({x, y, z});
        const Eigen::Vector3d ref = r.transpose() * (world - pose.center_m);
        const Eigen::Vector3i cell = prior.grid.WorldToIndex(ref).array().round().cast<int>();
        const bool inside = prior.grid.Contains(cell);
        expected += inside;
        auto [b, v] = problem.blocks().Locate({x, y, z});
        const float* got = problem.polytopes().Distances(b, v);
        ASSERT_EQ(got != nullptr, inside) << x << " " << y << " " << z;
        if (got && (x + y + z) % 7 == 0) {
          lookup.Distances(world, d.data());
          for (int k = 0; k < prior.num_directions(); ++k) EXPECT_NEAR(got[k], 2.0 * d[k], 1e-5);
          ++checked;
        }
      }
  EXPECT_EQ(n, expected);
  EXPECT_GT(n, 100);
  EXPECT_GT(checked, 10);
  // Stored for the pair (0, 2), oriented free → object: minus the world normals.
  ASSERT_EQ(problem.polytopes().pairs.size(), 1u);
  EXPECT_EQ(problem.polytopes().pairs[0].i, 0);
  EXPECT_EQ(problem.polytopes().pairs[0].j, 2);
  for (int k = 0; k < prior.num_directions(); ++k)
    EXPECT_LT((problem.polytopes().pairs[0].normals[k] + r * prior.directions[k]).norm(), 1e-9);
  std::string why;
  EXPECT_TRUE(problem.Check(&why)) << why;
}

// The memory guard's count for an object prior against what placing it
// really allocates (the prior as loaded and the problem's polytope storage),
// for several yaws and scales: never below, at most 1.5 times above.
TEST(ObjectPlacement, MemoryEstimateBoundsWhatPlacingAllocates) {
  const ObjectPrior prior = EllipsoidPrior();
  testing::ScratchDir dir;
  SaveObjectPrior(dir / "p.vdb", prior);
  GridSpec spec;
  spec.voxel_size_m = 0.25;
  spec.dims = {64, 64, 32};
  const std::int64_t loaded =
      4 * static_cast<std::int64_t>(prior.slot.size() + prior.distances.size());
  for (const double yaw : {0.0, 30.0, 45.0, 100.0})
    for (const double scale : {1.0, 1.4}) {
      ObjectPose pose;
      pose.center_m = {8.1, 7.9, 4.0};
      pose.yaw_deg = yaw;
      pose.scale = scale;
      const ObjectPlacement place = ObjectPlacement::Load(dir / "p.vdb", pose);
      LabelingProblem problem(3, PriorSet(3, WulffPrior{{WulffShape::Ball(0.5)}}));
      problem.AddBox({0, 0, 0}, {64, 64, 32});
      const std::int64_t n = place.AddTo(spec, 2, {0}, &problem);
      ASSERT_GT(n, 100);
      const VoxelPolytopes& p = problem.polytopes();
      const std::int64_t allocated = loaded + 4 * static_cast<std::int64_t>(p.slot.capacity() +
                                                                            p.distances.capacity());
      const std::int64_t estimate = EstimateObjectPriorMemory(prior, scale, spec);
      EXPECT_GE(estimate, allocated) << "yaw " << yaw << " scale " << scale;
      EXPECT_LE(estimate, 1.5 * static_cast<double>(allocated)) << "yaw " << yaw << " scale " << scale;
    }
}

TEST(ObjectPlacement, MissingFileAndBadScaleAreRefused) {
  testing::ScratchDir dir;
  EXPECT_THROW(ObjectPlacement::Load(dir / "none.vdb", ObjectPose{}), IoError);
  EXPECT_THROW(ObjectPlacement::Load(dir / "none.vdb", ObjectPose{}, 0.0), ValueError);
}

}  // namespace
}  // namespace semrec
