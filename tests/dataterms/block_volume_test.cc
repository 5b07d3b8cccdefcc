// The block layout's indexing against the grid: every voxel in one block, and
// Locate the inverse of Voxel.
#include <algorithm>
#include <numeric>
#include <set>
#include <vector>
#include <tuple>

#include <gtest/gtest.h>

#include "dataterms/block_volume.h"

namespace semrec {
namespace {

TEST(BlockLayout, EveryGridVoxelIsInExactlyOneBlock) {
  GridSpec spec;
  spec.voxel_size_m = 0.5;
  spec.dims = {19, 8, 9};  // edge blocks along x and z
  const BlockLayout layout(spec);
  EXPECT_EQ(layout.num_blocks(), 3 * 1 * 2);
  std::set<std::tuple<int, int, int>> seen;
  for (int b = 0; b < layout.num_blocks(); ++b)
    for (int v = 0; v < kDataBlockVoxels; ++v) {
      if (!layout.Inside(b, v)) continue;
      const Eigen::Vector3i ijk = layout.Voxel(b, v);
      ASSERT_TRUE((ijk.array() >= 0).all() && (ijk.array() < spec.dims.array()).all());
      EXPECT_TRUE(seen.insert({ijk.x(), ijk.y(), ijk.z()}).second);
      const auto [b2, v2] = layout.Locate(ijk);
      EXPECT_EQ(b2, b);
      EXPECT_EQ(v2, v);
    }
  EXPECT_EQ(seen.size(), static_cast<size_t>(19 * 8 * 9));
  // The Morton order visits every block once.
  std::vector<int> order = layout.MortonOrder();
  std::sort(order.begin(), order.end());
  std::vector<int> all(static_cast<size_t>(layout.num_blocks()));
  std::iota(all.begin(), all.end(), 0);
  EXPECT_EQ(order, all);
}

}  // namespace
}  // namespace semrec
