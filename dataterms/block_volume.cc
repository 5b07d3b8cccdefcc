#include "dataterms/block_volume.h"

#include <algorithm>
#include <cstdint>

#include "engine/core/errors.h"

namespace semrec {

BlockLayout::BlockLayout(const GridSpec& spec) : spec_(spec) {
  blocks_per_axis_ = (spec.dims.array() + (kDataBlockDim - 1)) / kDataBlockDim;
  coords_.reserve(static_cast<size_t>(blocks_per_axis_.prod()));
  for (int z = 0; z < blocks_per_axis_.z(); ++z)
    for (int y = 0; y < blocks_per_axis_.y(); ++y)
      for (int x = 0; x < blocks_per_axis_.x(); ++x) coords_.emplace_back(x, y, z);
}

namespace {
// Spreads the low 21 bits of v to every third bit.
std::uint64_t Spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}
}  // namespace

std::vector<int> BlockLayout::MortonOrder() const {
  std::vector<std::pair<std::uint64_t, int>> keyed(coords_.size());
  for (size_t b = 0; b < coords_.size(); ++b) {
    const Eigen::Vector3i& c = coords_[b];
    keyed[b] = {Spread3(c.x()) | Spread3(c.y()) << 1 | Spread3(c.z()) << 2, static_cast<int>(b)};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<int> order(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) order[i] = keyed[i].second;
  return order;
}

std::pair<int, int> BlockLayout::Locate(const Eigen::Vector3i& ijk) const {
  SEMREC_CHECK(spec_.Contains(ijk), "voxel ({}, {}, {}) outside the grid", ijk.x(), ijk.y(),
               ijk.z());
  const Eigen::Vector3i c = ijk / kDataBlockDim;
  const Eigen::Vector3i l = ijk - kDataBlockDim * c;
  const int b = c.x() + blocks_per_axis_.x() * (c.y() + blocks_per_axis_.y() * c.z());
  return {b, l.x() + kDataBlockDim * (l.y() + kDataBlockDim * l.z())};
}

}  // namespace semrec
