// Speckle removal and geometric consistency on hand-made depth maps.
#include "mvs/stereo/depth_filters.h"

#include <gtest/gtest.h>

namespace semrec {
namespace {

TEST(RemoveSpeckles, RemovesSmallRegionsAndKeepsLargeOnes) {
  FloatImage depth(20, 20, {"Z"}, 5.0f), conf(20, 20, {"confidence"}, 0.5f);
  for (int y = 2; y < 5; ++y)
    for (int x = 2; x < 5; ++x) depth.at(x, y) = 9.0f;  // 9-pixel island at another depth
  depth.at(15, 15) = 0.0f;                              // a hole stays a hole
  const int removed = RemoveSpeckles(&depth, &conf, 10, 0.02);
  EXPECT_EQ(removed, 9);
  EXPECT_EQ(depth.at(3, 3), 0.0f);
  EXPECT_EQ(conf.at(3, 3), 0.0f);
  EXPECT_EQ(depth.at(10, 10), 5.0f);  // the big region (390 px) stays
  EXPECT_EQ(RemoveSpeckles(&depth, &conf, 0, 0.02), 0);  // 0 = off
}

TEST(RemoveSpeckles, SmoothSlopeIsOneRegion) {
  FloatImage depth(30, 1, {"Z"});
  for (int x = 0; x < 30; ++x) depth.at(x, 0) = 5.0f + 0.01f * x;  // steps of 0.2%
  EXPECT_EQ(RemoveSpeckles(&depth, nullptr, 29, 0.01), 0);
  EXPECT_EQ(RemoveSpeckles(&depth, nullptr, 30, 0.01), 30);
}

TEST(FilterByConsistency, KeepsAgreeingDepthsOnly) {
  const Camera cam = Camera::Create(CameraModel::kPinhole, 40, 30, {40, 40, 20, 15});
  const Rigid3d ref;  // identity
  const Rigid3d nbr(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-0.5, 0, 0));  // centre at x = 0.5
  // Both see the fronto-parallel plane z = 4; the neighbour's map is exact.
  FloatImage d_ref(40, 30, {"Z"}, 4.0f), d_nbr(40, 30, {"Z"}, 4.0f);
  d_ref.at(10, 10) = 4.4f;  // 10% off: no neighbour agrees
  const std::vector<DepthView> nbrs = {{&cam, nbr, &d_nbr}};
  const int cleared = FilterByConsistency(cam, ref, nbrs, 1, 0.01, &d_ref, nullptr);
  EXPECT_EQ(d_ref.at(10, 10), 0.0f);
  EXPECT_EQ(d_ref.at(20, 15), 4.0f);
  // The neighbour sees only x >= 5 of the reference (disparity 40 * 0.5 / 4 = 5 px).
  EXPECT_EQ(d_ref.at(2, 15), 0.0f);
  EXPECT_EQ(cleared, 5 * 30 + 1);  // columns 0..4 unseen, plus the wrong pixel
}

}  // namespace
}  // namespace semrec
