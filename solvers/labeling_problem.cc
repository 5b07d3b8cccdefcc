#include "solvers/labeling_problem.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

int FloorDiv(int a) { return a >= 0 ? a / kBlockDim : -((-a + kBlockDim - 1) / kBlockDim); }

const Eigen::Vector3i kDirs[6] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};

}  // namespace

int BlockGrid::Add(const Eigen::Vector3i& coord) {
  auto [it, inserted] = index_.emplace(coord, size());
  if (inserted) coords_.push_back(coord);
  return it->second;
}

int BlockGrid::Find(const Eigen::Vector3i& coord) const {
  auto it = index_.find(coord);
  return it == index_.end() ? -1 : it->second;
}

int BlockGrid::Neighbour(int b, int dir) const { return Find(coords_[b] + kDirs[dir]); }

std::pair<int, int> BlockGrid::Locate(const Eigen::Vector3i& voxel) const {
  const Eigen::Vector3i c(FloorDiv(voxel.x()), FloorDiv(voxel.y()), FloorDiv(voxel.z()));
  const Eigen::Vector3i l = voxel - kBlockDim * c;
  return {Find(c), LocalIndex(l.x(), l.y(), l.z())};
}

LabelingProblem::LabelingProblem(int num_labels, PriorSet priors)
    : num_labels_(num_labels), priors_(std::move(priors)) {}

int LabelingProblem::AddBlock(const Eigen::Vector3i& block_coord) {
  const int before = grid_.size();
  const int b = grid_.Add(block_coord);
  if (b == before) {
    costs_.resize(costs_.size() + static_cast<size_t>(num_labels_) * kBlockVoxels, 0.0f);
    active_.resize(active_.size() + kBlockVoxels, 1);
    if (!prior_weight_.empty()) prior_weight_.resize(prior_weight_.size() + kBlockVoxels, 1.0f);
    if (!polytopes_.empty()) polytopes_.slot.resize(polytopes_.slot.size() + kBlockVoxels, -1);
  }
  return b;
}

void LabelingProblem::AddBox(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  for (int bz = FloorDiv(lo.z()); bz <= FloorDiv(hi.z() - 1); ++bz)
    for (int by = FloorDiv(lo.y()); by <= FloorDiv(hi.y() - 1); ++by)
      for (int bx = FloorDiv(lo.x()); bx <= FloorDiv(hi.x() - 1); ++bx) {
        const int before = grid_.size();
        const int b = AddBlock({bx, by, bz});
        if (b != before) continue;  // existing block: keep its mask
        for (int v = 0; v < kBlockVoxels; ++v) {
          const Eigen::Vector3i p = kBlockDim * Eigen::Vector3i(bx, by, bz) +
                                    Eigen::Vector3i(v % 8, (v / 8) % 8, v / 64);
          active_[static_cast<size_t>(b) * kBlockVoxels + v] =
              (p.array() >= lo.array()).all() && (p.array() < hi.array()).all();
        }
      }
}

std::pair<int, int> LabelingProblem::LocateOrThrow(const Eigen::Vector3i& voxel) const {
  auto loc = grid_.Locate(voxel);
  if (loc.first < 0)
    throw ValueError(fmt::format("voxel ({}, {}, {}) lies in no block of the problem", voxel.x(),
                                 voxel.y(), voxel.z()));
  return loc;
}

void LabelingProblem::SetActive(const Eigen::Vector3i& voxel, bool active) {
  auto [b, v] = LocateOrThrow(voxel);
  active_[static_cast<size_t>(b) * kBlockVoxels + v] = active;
}

bool LabelingProblem::IsActive(const Eigen::Vector3i& voxel) const {
  auto [b, v] = grid_.Locate(voxel);
  return b >= 0 && active_[static_cast<size_t>(b) * kBlockVoxels + v];
}

void LabelingProblem::SetDataCost(const Eigen::Vector3i& voxel, int label, float cost) {
  if (label < 0 || label >= num_labels_)
    throw ValueError(fmt::format("label {} out of range [0, {})", label, num_labels_));
  auto [b, v] = LocateOrThrow(voxel);
  costs_[(static_cast<size_t>(b) * num_labels_ + label) * kBlockVoxels + v] = cost;
}

float LabelingProblem::DataCost(const Eigen::Vector3i& voxel, int label) const {
  auto [b, v] = LocateOrThrow(voxel);
  return costs_[(static_cast<size_t>(b) * num_labels_ + label) * kBlockVoxels + v];
}

void LabelingProblem::SetPriorWeight(const Eigen::Vector3i& voxel, float weight) {
  auto [b, v] = LocateOrThrow(voxel);
  if (prior_weight_.empty()) prior_weight_.assign(active_.size(), 1.0f);
  prior_weight_[static_cast<size_t>(b) * kBlockVoxels + v] = weight;
}

int VoxelPolytopes::Find(int i, int j) const {
  for (size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].i == i && pairs[k].j == j) return static_cast<int>(k);
  return -1;
}

void LabelingProblem::SetPolytopeTransition(int a, int b, std::vector<Eigen::Vector3d> normals) {
  if (a < 0 || b < 0 || a >= num_labels_ || b >= num_labels_ || a == b)
    throw ValueError(fmt::format("polytope transition {} -> {}: labels must differ and lie in [0, {})",
                                 a, b, num_labels_));
  if (polytopes_.Find(std::min(a, b), std::max(a, b)) >= 0)
    throw ValueError(fmt::format("polytope transition {} -> {}: the pair has polytopes already", a, b));
  if (normals.empty()) throw ValueError("polytope transition: no normals");
  if (!polytopes_.empty() && normals.size() != polytopes_.num_normals())
    throw ValueError(fmt::format("polytope transition {} -> {}: {} normals, the others have {}", a, b,
                                 normals.size(), polytopes_.num_normals()));
  // Stored for i < j, oriented from i into j: W^{ba} = −W^{ab}, whose normals are −n.
  if (a > b)
    for (auto& n : normals) n = -n;
  if (polytopes_.empty()) polytopes_.slot.assign(active_.size(), -1);
  polytopes_.pairs.push_back({std::min(a, b), std::max(a, b), std::move(normals)});
}

void LabelingProblem::SetVoxelPolytope(const Eigen::Vector3i& voxel, const float* distances) {
  if (polytopes_.empty()) throw ValueError("SetVoxelPolytope before SetPolytopeTransition");
  auto [b, v] = LocateOrThrow(voxel);
  std::int32_t& s = polytopes_.slot[static_cast<size_t>(b) * kBlockVoxels + v];
  const size_t m = polytopes_.num_normals();
  if (s < 0) {
    s = static_cast<std::int32_t>(polytopes_.distances.size() / m);
    polytopes_.distances.resize(polytopes_.distances.size() + m);
  }
  std::copy(distances, distances + m, polytopes_.distances.begin() + static_cast<std::ptrdiff_t>(s * m));
}

void LabelingProblem::ReserveVoxelPolytopes(std::int64_t voxels) {
  if (polytopes_.empty()) throw ValueError("ReserveVoxelPolytopes before SetPolytopeTransition");
  if (voxels > 0) polytopes_.distances.reserve(static_cast<size_t>(voxels) * polytopes_.num_normals());
}

std::int64_t LabelingProblem::num_active_voxels() const {
  std::int64_t n = 0;
  for (auto a : active_) n += a != 0;
  return n;
}

bool LabelingProblem::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (num_labels_ < 2 || num_labels_ > 32)
    return fail(fmt::format("num_labels {} must be in [2, 32]", num_labels_));
  if (priors_.num_labels() != num_labels_)
    return fail(fmt::format("priors have {} labels but the problem has {}", priors_.num_labels(),
                            num_labels_));
  std::string inner;
  if (!priors_.Check(&inner)) return fail("priors: " + inner);
  auto voxel_name = [&](size_t b, int v) {
    const Eigen::Vector3i p = kBlockDim * grid_.coord(static_cast<int>(b)) +
                              Eigen::Vector3i(v % 8, (v / 8) % 8, v / 64);
    return fmt::format("({}, {}, {})", p.x(), p.y(), p.z());
  };
  for (size_t b = 0; b < static_cast<size_t>(grid_.size()); ++b)
    for (int i = 0; i < num_labels_; ++i)
      for (int v = 0; v < kBlockVoxels; ++v) {
        const float c = costs_[(b * num_labels_ + i) * kBlockVoxels + v];
        if (!std::isfinite(c))
          return fail(fmt::format("data cost of label {} at voxel {} is {}; must be finite", i,
                                  voxel_name(b, v), c));
      }
  for (size_t k = 0; k < prior_weight_.size(); ++k)
    if (!std::isfinite(prior_weight_[k]) || prior_weight_[k] < 0)
      return fail(fmt::format("prior weight at voxel {} is {}; must be finite and >= 0",
                              voxel_name(k / kBlockVoxels, static_cast<int>(k % kBlockVoxels)),
                              prior_weight_[k]));
  for (const PolytopePair& pp : polytopes_.pairs) {
    const size_t summands = priors_.Get(pp.i, pp.j).summands.size();
    if (summands != 1)
      return fail(fmt::format("the prior of the polytope transition ({}, {}) has {} summands; must be 1",
                              pp.i, pp.j, summands));
    for (size_t k = 0; k < pp.normals.size(); ++k)
      if (!pp.normals[k].allFinite() || std::abs(pp.normals[k].norm() - 1.0) > 1e-6)
        return fail(fmt::format("polytope normal {} of ({}, {}) has length {}; must be a finite unit vector",
                                k, pp.i, pp.j, pp.normals[k].norm()));
  }
  {
    const size_t m = polytopes_.num_normals();
    for (size_t k = 0; k < polytopes_.slot.size(); ++k) {
      const std::int32_t s = polytopes_.slot[k];
      if (s < 0) continue;
      for (size_t n = 0; n < m; ++n) {
        const float d = polytopes_.distances[static_cast<size_t>(s) * m + n];
        if (!std::isfinite(d) || d < 0)
          return fail(fmt::format("polytope distance {} at voxel {} is {}; must be finite and >= 0", n,
                                  voxel_name(k / kBlockVoxels, static_cast<int>(k % kBlockVoxels)), d));
      }
    }
  }
  return true;
}

}  // namespace semrec
