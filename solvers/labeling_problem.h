// The convex multi-label problem of Zach/Häne/Pollefeys on a sparse voxel
// domain: labels 0..N−1 (0 = free space), data costs ρ^i_s per voxel, and a
// Wulff-shape prior per label transition (priors/prior_set.h), optionally
// scaled per voxel (spatially varying priors: W_s = w_s · W^{ij}).
//
// The domain is a set of 8³ blocks (BlockGrid); within a block single voxels
// may be inactive (they are not part of the problem and cut every edge they
// touch), so any voxel set can be expressed. Edges join s and s + e_k when
// both are active. docs/solver.md lists the seams for octree cells and ray
// potentials.
//
//   LabelingProblem problem(3, PriorSet(3, WulffPrior{{WulffShape::Ball(0.5)}}));
//   problem.AddBox({0, 0, 0}, {20, 16, 9});             // activates exactly these voxels
//   problem.SetDataCost({3, 4, 5}, /*label=*/1, 0.7f);
//   std::string why; if (!problem.Check(&why)) throw ValueError(why);
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "priors/prior_set.h"

namespace semrec {

inline constexpr int kBlockDim = 8;
inline constexpr int kBlockVoxels = kBlockDim * kBlockDim * kBlockDim;
// Voxel index inside a block: x fastest.
inline constexpr int LocalIndex(int x, int y, int z) { return x + kBlockDim * (y + kBlockDim * z); }

// Which 8³ blocks exist and who their face neighbours are. Block b covers
// voxels 8·coord(b) + [0, 8)³.
class BlockGrid {
 public:
  // Returns the index of the block with this coordinate, adding it if new.
  int Add(const Eigen::Vector3i& coord);
  int Find(const Eigen::Vector3i& coord) const;  // −1 when absent
  int size() const { return static_cast<int>(coords_.size()); }
  const Eigen::Vector3i& coord(int b) const { return coords_[b]; }
  // Neighbour of block b across face `dir` (0..2: +x,+y,+z; 3..5: −x,−y,−z), or −1.
  int Neighbour(int b, int dir) const;
  // Splits a voxel coordinate into (block index or −1, local index).
  std::pair<int, int> Locate(const Eigen::Vector3i& voxel) const;

 private:
  struct Hash {
    size_t operator()(const Eigen::Vector3i& c) const {
      return (static_cast<size_t>(c.x()) * 73856093u) ^ (static_cast<size_t>(c.y()) * 19349663u) ^
             (static_cast<size_t>(c.z()) * 83492791u);
    }
  };
  std::vector<Eigen::Vector3i> coords_;
  std::unordered_map<Eigen::Vector3i, int, Hash> index_;
};

// Per-voxel polytope Wulff shapes of some transitions a → b_k (object shape
// priors, priors/object_prior_lookup.h, for object → free and, optionally,
// object → ground): in the voxels that have one, the pair's shape is
// W_s = {p : n_kᵀp ≤ d_{s,k}}, one distance vector per voxel shared by the
// transitions, one normal set per pair i < j, oriented from region i into
// region j. The prior weight scales it like every other shape (w_s·W_s).
struct PolytopePair {
  int i = 0, j = 0;                      // the pair, i < j
  std::vector<Eigen::Vector3d> normals;  // unit; W_s must be bounded
};

struct VoxelPolytopes {
  std::vector<PolytopePair> pairs;
  std::vector<std::int32_t> slot;  // per voxel, block-major; −1 = the PriorSet shapes
  std::vector<float> distances;    // slot * num_normals() + k, finite, >= 0
  bool empty() const { return pairs.empty(); }
  size_t num_normals() const { return pairs.empty() ? 0 : pairs.front().normals.size(); }
  // Index into `pairs` of the pair i < j, or −1.
  int Find(int i, int j) const;
  // d of voxel v of block b, nullptr when it has none.
  const float* Distances(size_t b, int v) const {
    const std::int32_t s = slot.empty() ? -1 : slot[b * kBlockVoxels + v];
    return s < 0 ? nullptr : distances.data() + static_cast<size_t>(s) * num_normals();
  }
};

class LabelingProblem {
 public:
  LabelingProblem(int num_labels, PriorSet priors);

  // Activates every voxel of the block (data costs 0). Returns its index.
  int AddBlock(const Eigen::Vector3i& block_coord);
  // Activates exactly the voxels in [lo, hi) (adding blocks as needed; voxels
  // of those blocks outside the box stay inactive unless activated otherwise).
  void AddBox(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi);
  // Throws ValueError naming the voxel when it lies in no block / the label is out of range.
  void SetActive(const Eigen::Vector3i& voxel, bool active);
  void SetDataCost(const Eigen::Vector3i& voxel, int label, float cost);
  float DataCost(const Eigen::Vector3i& voxel, int label) const;
  // Per-voxel scale of every Wulff shape (default 1): spatially varying priors.
  void SetPriorWeight(const Eigen::Vector3i& voxel, float weight);
  bool IsActive(const Eigen::Vector3i& voxel) const;
  // Object shape priors: the transition a → b (a != b; normals point out of
  // region a into region b) gets per-voxel polytopes in the voxels given to
  // SetVoxelPolytope and keeps its PriorSet shape elsewhere. Its PriorSet
  // prior must have one summand (Check()). Once per pair; every call gives
  // the same number of normals (the distances are shared).
  void SetPolytopeTransition(int a, int b, std::vector<Eigen::Vector3d> normals);
  // normals().size() distances for this voxel (replaces earlier ones).
  void SetVoxelPolytope(const Eigen::Vector3i& voxel, const float* distances);
  // Room for the distances of `voxels` polytope voxels (after the first
  // SetPolytopeTransition), so that the storage is what the memory guard
  // counted rather than up to twice that from vector growth.
  void ReserveVoxelPolytopes(std::int64_t voxels);
  const VoxelPolytopes& polytopes() const { return polytopes_; }

  int num_labels() const { return num_labels_; }
  const PriorSet& priors() const { return priors_; }
  const BlockGrid& blocks() const { return grid_; }
  std::int64_t num_active_voxels() const;
  // Block-major storage: costs[(b * N + label) * 512 + v], active[b * 512 + v],
  // prior_weight[b * 512 + v] (empty when every weight is 1).
  const std::vector<float>& costs() const { return costs_; }
  const std::vector<std::uint8_t>& active() const { return active_; }
  const std::vector<float>& prior_weights() const { return prior_weight_; }

  // Priors valid, N in [2, 32], finite costs, finite weights ≥ 0. The message
  // names the field, the voxel and the value.
  bool Check(std::string* why) const;

 private:
  std::pair<int, int> LocateOrThrow(const Eigen::Vector3i& voxel) const;

  int num_labels_;
  PriorSet priors_;
  BlockGrid grid_;
  std::vector<float> costs_;
  std::vector<std::uint8_t> active_;
  std::vector<float> prior_weight_;
  VoxelPolytopes polytopes_;
};

}  // namespace semrec
