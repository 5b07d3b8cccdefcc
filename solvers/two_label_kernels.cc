// Kernels of the two-label fast path; same pass structure and determinism
// argument as kernels.cc.
#include <algorithm>
#include <cmath>

#include "solvers/kernel_context.h"

namespace semrec {
namespace {

constexpr int kStride[3] = {1, 8, 64};
constexpr size_t V = kBlockVoxels;

inline std::pair<int, int> Across(const KernelContext& c, int b, int v, int dir) {
  const int k = dir % 3;
  const int l = (v >> (3 * k)) & 7;
  if (dir < 3) return l < 7 ? std::pair{b, v + kStride[k]} : std::pair{c.neighbours[b][k], v - 7 * kStride[k]};
  return l > 0 ? std::pair{b, v - kStride[k]} : std::pair{c.neighbours[b][dir], v + 7 * kStride[k]};
}

// (ρ^1 − ρ^0) + (Kᵀp)_s with (Kᵀp)_s = −Σ_{+k} p_s,k + Σ_{−k} p_{s−e_k},k, summed over summands.
float PrimalGradient(const KernelContext& c, const SolverState& s, int b, int v, std::uint8_t f) {
  const int S = s.num_slots;
  const float* rho = c.problem->costs().data() + static_cast<size_t>(b) * 2 * V;
  float g = rho[V + v] - rho[v];
  const float* p = s.p.data() + static_cast<size_t>(b) * S * 3 * V;
  for (int k = 0; k < 3; ++k) {
    if (f & (1 << k))
      for (int m = 0; m < S; ++m) g -= p[(m * 3 + k) * V + v];
    if (f & (8 << k)) {
      auto [nb, nv] = Across(c, b, v, 3 + k);
      const float* pn = s.p.data() + static_cast<size_t>(nb) * S * 3 * V;
      for (int m = 0; m < S; ++m) g += pn[(m * 3 + k) * V + nv];
    }
  }
  return g;
}

}  // namespace

SolverState TwoLabelInitialState(const KernelContext& c) {
  SolverState s;
  s.kind = SolverKind::kTwoLabel;
  s.num_labels = 2;
  s.num_slots = static_cast<int>(c.slots.size());
  for (int b = 0; b < c.num_blocks; ++b) s.block_coords.push_back(c.problem->blocks().coord(b));
  const size_t nv = static_cast<size_t>(c.num_blocks) * V;
  s.x.assign(nv, 0.0f);
  for (size_t k = 0; k < nv; ++k)
    if (c.flags[k] & kActiveBit) s.x[k] = 0.5f;
  s.xbar = s.x;
  s.p.assign(nv * s.num_slots * 3, 0.0f);
  return s;
}

void TwoLabelPrimalPass(const KernelContext& c, float theta, SolverState* s, int b) {
  const int S = s->num_slots;
  float* u = s->x.data() + static_cast<size_t>(b) * V;
  float* ub = s->xbar.data() + static_cast<size_t>(b) * V;
  for (int v = 0; v < static_cast<int>(V); ++v) {
    const std::uint8_t f = c.flags[static_cast<size_t>(b) * V + v];
    if (!(f & kActiveBit)) continue;
    const int deg = __builtin_popcount(f & 63) * S;
    const float tau = deg > 0 ? 1.0f / static_cast<float>(deg) : 1.0f;
    const float nw = std::clamp(u[v] - tau * PrimalGradient(c, *s, b, v, f), 0.0f, 1.0f);
    ub[v] = nw + theta * (nw - u[v]);
    u[v] = nw;
  }
}

void TwoLabelDualPass(const KernelContext& c, SolverState* s, int b) {
  const int S = s->num_slots;
  float* p = s->p.data() + static_cast<size_t>(b) * S * 3 * V;
  const float* ub = s->xbar.data() + static_cast<size_t>(b) * V;
  const auto& weights = c.problem->prior_weights();
  for (int v = 0; v < static_cast<int>(V); ++v) {
    const std::uint8_t f = c.flags[static_cast<size_t>(b) * V + v];
    if (!(f & kActiveBit) || !(f & 7)) continue;
    float grad[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      if (f & (1 << k)) {
        auto [nb, nv] = Across(c, b, v, k);
        grad[k] = s->xbar[static_cast<size_t>(nb) * V + nv] - ub[v];
      }
    const float w = weights.empty() ? 1.0f : weights[static_cast<size_t>(b) * V + v];
    for (int m = 0; m < S; ++m) {
      Eigen::Vector3d q;
      for (int k = 0; k < 3; ++k) q[k] = p[(m * 3 + k) * V + v] + 0.5f * grad[k];
      q = ProjectSlotVoxel(c, m, b, v, w, q);
      for (int k = 0; k < 3; ++k) p[(m * 3 + k) * V + v] = static_cast<float>(q[k]);
    }
  }
}

BlockEnergy TwoLabelEvaluateBlock(const KernelContext& c, const SolverState& s, int b) {
  const float* u = s.x.data() + static_cast<size_t>(b) * V;
  const float* rho = c.problem->costs().data() + static_cast<size_t>(b) * 2 * V;
  const auto& weights = c.problem->prior_weights();
  BlockEnergy e;
  for (int v = 0; v < static_cast<int>(V); ++v) {
    const std::uint8_t f = c.flags[static_cast<size_t>(b) * V + v];
    if (!(f & kActiveBit)) continue;
    const double d = static_cast<double>(rho[V + v]) - rho[v];
    e.primal += rho[v] + d * u[v];
    e.dual += rho[v] + std::min(0.0, static_cast<double>(PrimalGradient(c, s, b, v, f)));
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k)
      if (f & (1 << k)) {
        auto [nb, nv] = Across(c, b, v, k);
        grad[k] = static_cast<double>(s.x[static_cast<size_t>(nb) * V + nv]) - u[v];
      }
    const double w = weights.empty() ? 1.0 : weights[static_cast<size_t>(b) * V + v];
    for (size_t m = 0; m < c.slots.size(); ++m) e.primal += SlotSupport(c, static_cast<int>(m), b, v, w, grad);
  }
  return e;
}

}  // namespace semrec
