// A dense grid (GridSpec) cut into 8³ blocks, the layout every volumetric
// stage shares: block b covers voxels 8·coord(b) + [0, 8)³ (the solver's
// BlockGrid uses the same convention), voxel v of a block is x-fastest, and
// voxels of edge blocks outside spec.dims are marked outside.
//
//   BlockLayout layout(spec);
//   for (int b = 0; b < layout.num_blocks(); ++b)
//     for (int v = 0; v < kDataBlockVoxels; ++v)
//       if (layout.Inside(b, v)) { Eigen::Vector3i ijk = layout.Voxel(b, v); ... }
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/volume/grid_spec.h"

namespace semrec {

// A std::allocator whose value-initialization is default-initialization:
// BlockFloats(n) is not zero-filled, so that the accumulation's parallel block
// loop writes (and first-touches) each block's values itself, cache-hot,
// instead of one thread zeroing hundreds of MiB beforehand.
template <typename T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
using BlockFloats = std::vector<float, DefaultInitAllocator<float>>;

inline constexpr int kDataBlockDim = 8;
inline constexpr int kDataBlockVoxels = kDataBlockDim * kDataBlockDim * kDataBlockDim;

class BlockLayout {
 public:
  BlockLayout() = default;
  explicit BlockLayout(const GridSpec& spec);

  const GridSpec& spec() const { return spec_; }
  int num_blocks() const { return static_cast<int>(coords_.size()); }
  const Eigen::Vector3i& coord(int b) const { return coords_[b]; }
  const std::vector<Eigen::Vector3i>& coords() const { return coords_; }
  Eigen::Vector3i Voxel(int b, int v) const {
    return kDataBlockDim * coords_[b] +
           Eigen::Vector3i(v % kDataBlockDim, (v / kDataBlockDim) % kDataBlockDim,
                           v / (kDataBlockDim * kDataBlockDim));
  }
  bool Inside(int b, int v) const { return spec_.Contains(Voxel(b, v)); }
  // Block index and local index of a voxel inside spec.dims.
  std::pair<int, int> Locate(const Eigen::Vector3i& ijk) const;
  // All block indices in Morton (Z-curve) order of their coordinates: a
  // contiguous range of it is a compact cluster of blocks, whose rays into a
  // view hit the same pixels, so a task walking it finds them in cache.
  std::vector<int> MortonOrder() const;

 private:
  GridSpec spec_;
  Eigen::Vector3i blocks_per_axis_ = Eigen::Vector3i::Zero();
  std::vector<Eigen::Vector3i> coords_;
};

}  // namespace semrec
