// Internal to solvers/: the read-only tables of one solve (topology flags,
// neighbour table, dual slots, step sizes) and the per-block kernels.
//
//   KernelContext ctx = BuildKernelContext(problem);
//   PrimalLabelPass(ctx, theta, &state, b);  TransitionDualPass(ctx, theta, &state, b);
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "priors/wulff_shape.h"
#include "solvers/labeling_problem.h"
#include "solvers/solver_state.h"

namespace semrec {

// Per-voxel topology bits: +x,+y,+z edge (1,2,4), −x,−y,−z edge (8,16,32), active (64).
inline constexpr std::uint8_t kActiveBit = 64;

struct DualSlot {
  int i = 0, j = 0;  // the pair i < j this summand belongs to
  WulffShape shape = WulffShape::Ball(0);
  float ball_radius = -1;  // ≥ 0 when the shape is an origin-centred ball (fast path)
};

struct KernelContext {
  int num_labels = 0;
  int num_blocks = 0;
  const LabelingProblem* problem = nullptr;
  std::vector<std::array<int, 6>> neighbours;  // per block, −1 when absent
  std::vector<std::uint8_t> flags;             // per voxel, block-major
  std::vector<DualSlot> slots;
  std::vector<int> pair_slot_begin;            // per pair index, plus one end entry
  std::vector<float> tau_xt;                   // N*N, step of x^{ij}
  float sigma_lm = 0;                          // λ and μ steps, 1/(N+1)
  // Object shape priors (LabelingProblem::polytopes()): per slot, the index
  // of its polytope pair (−1: none; such a pair has one slot), and which
  // blocks have voxels with polytopes.
  std::vector<int> slot_polytope;
  std::vector<std::uint8_t> block_has_polytope;
  bool HasPolytopes(int block) const { return !block_has_polytope.empty() && block_has_polytope[block]; }
  bool SlotHasPolytopes(int m, int block) const { return HasPolytopes(block) && slot_polytope[m] >= 0; }
};

KernelContext BuildKernelContext(const LabelingProblem& problem);

// Slot m's dual at voxel v of block b projected onto w·W (w ≥ 0: the prior
// weight): the voxel's polytope when it has one and the slot is a polytope pair's, the
// slot's shape otherwise. The scalar path the block kernels use for slots
// with polytopes.
Eigen::Vector3d ProjectSlotVoxel(const KernelContext& ctx, int m, int b, int v, double w,
                                 const Eigen::Vector3d& q);
// w·σ_W(y) for the same shape.
double SlotSupport(const KernelContext& ctx, int m, int b, int v, double w, const Eigen::Vector3d& y);
// IEEE binary16 <-> float, round to nearest even (the half-precision storage).
std::uint16_t FloatToHalf(float f);
float HalfToFloat(std::uint16_t h);
// The uniform, feasible start: x = 1/N, x^{ij} = 1/N² on existing edges, duals 0;
// `half`: x^{ij} and p stored as binary16 (SolverState::xt_half, p_half).
SolverState InitialState(const KernelContext& ctx, bool half = false);

// Replaces the primal of a fresh state `s` (multi-label or two-label) by
// `soft` (LabelingSolution::soft layout, renormalised per voxel) and the
// transitions x^{ij}_k(s) by x^i(s)·x^j(s + e_k), which satisfies both
// marginalisation constraints; x̄ = x. Throws ValueError for a wrong size or a
// voxel whose values are negative, not finite or all 0.
void SetInitialPrimal(const KernelContext& ctx, const std::vector<float>& soft, SolverState* s);

// One block of the primal x^i step (+ over-relaxation into xbar).
void PrimalLabelPass(const KernelContext& ctx, float theta, SolverState* s, int block);
// One block of the fused x^{ij} step + all dual steps (p, λ, μ).
void TransitionDualPass(const KernelContext& ctx, float theta, SolverState* s, int block);

struct BlockEnergy {
  double primal = 0, dual = 0, residual = 0;
};
BlockEnergy EvaluateBlock(const KernelContext& ctx, const SolverState& s, int block);

}  // namespace semrec

namespace semrec {

// Two-label fast path (TV-Flux, seed Eq. 5): u = x^1 ∈ [0, 1],
// min_u max_{p_m ∈ w_s W_m} Σ_s (Σ_m p_m)ᵀ∇u + (ρ^1 − ρ^0) u. Exactly the
// multi-label relaxation for N = 2 (docs/solver.md), with 1 + 1 + 3S floats per voxel.
SolverState TwoLabelInitialState(const KernelContext& ctx);
void TwoLabelPrimalPass(const KernelContext& ctx, float theta, SolverState* s, int block);
void TwoLabelDualPass(const KernelContext& ctx, SolverState* s, int block);
BlockEnergy TwoLabelEvaluateBlock(const KernelContext& ctx, const SolverState& s, int block);

}  // namespace semrec
