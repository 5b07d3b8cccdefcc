#include "solvers/kernel_context.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>
#if !defined(__FLT16_MANT_DIG__)
#include <Imath/half.h>
#endif

#include "engine/core/errors.h"
#include "priors/object_prior_projection.h"

namespace semrec {

// GCC has _Float16 on x86-64 (what the measured figures use); clang 14 does
// not (the sanitizer tree, scripts/test-sanitizers), and gets Imath's
// conversions: the same IEEE round-to-nearest-even, the same bits
// (tests/solvers/half_test.cc compares the two).
#if defined(__FLT16_MANT_DIG__)
std::uint16_t FloatToHalf(float f) {
  const _Float16 h = static_cast<_Float16>(f);
  std::uint16_t u;
  std::memcpy(&u, &h, 2);
  return u;
}

float HalfToFloat(std::uint16_t u) {
  _Float16 h;
  std::memcpy(&h, &u, 2);
  return static_cast<float>(h);
}
#else
std::uint16_t FloatToHalf(float f) { return imath_float_to_half(f); }

float HalfToFloat(std::uint16_t u) { return imath_half_to_float(u); }
#endif

KernelContext BuildKernelContext(const LabelingProblem& problem) {
  KernelContext c;
  const int n = problem.num_labels();
  const BlockGrid& grid = problem.blocks();
  c.num_labels = n;
  c.num_blocks = grid.size();
  c.problem = &problem;
  c.neighbours.resize(c.num_blocks);
  for (int b = 0; b < c.num_blocks; ++b)
    for (int d = 0; d < 6; ++d) c.neighbours[b][d] = grid.Neighbour(b, d);
  const auto& active = problem.active();
  c.flags.assign(active.size(), 0);
  const int stride[3] = {1, 8, 64};
  for (int b = 0; b < c.num_blocks; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      if (!active[static_cast<size_t>(b) * kBlockVoxels + v]) continue;
      std::uint8_t f = kActiveBit;
      const int l[3] = {v % 8, (v / 8) % 8, v / 64};
      for (int k = 0; k < 3; ++k) {
        // +e_k
        int nb = b, nv = v + stride[k];
        if (l[k] == 7) nb = c.neighbours[b][k], nv = v - 7 * stride[k];
        if (nb >= 0 && active[static_cast<size_t>(nb) * kBlockVoxels + nv]) f |= 1 << k;
        // −e_k
        nb = b, nv = v - stride[k];
        if (l[k] == 0) nb = c.neighbours[b][3 + k], nv = v + 7 * stride[k];
        if (nb >= 0 && active[static_cast<size_t>(nb) * kBlockVoxels + nv]) f |= 8 << k;
      }
      c.flags[static_cast<size_t>(b) * kBlockVoxels + v] = f;
    }
  const PriorSet& priors = problem.priors();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      c.pair_slot_begin.push_back(static_cast<int>(c.slots.size()));
      for (const auto& shape : priors.Get(i, j).summands) {
        DualSlot s{i, j, shape, -1.0f};
        if (shape.kind() == WulffKind::kBall) s.ball_radius = static_cast<float>(shape.radius());
        c.slots.push_back(s);
      }
    }
  c.pair_slot_begin.push_back(static_cast<int>(c.slots.size()));
  c.slot_polytope.assign(c.slots.size(), -1);
  if (const VoxelPolytopes& poly = problem.polytopes(); !poly.empty()) {
    for (size_t k = 0; k < poly.pairs.size(); ++k)  // each such pair has one summand (Check())
      c.slot_polytope[c.pair_slot_begin[priors.PairIndex(poly.pairs[k].i, poly.pairs[k].j)]] =
          static_cast<int>(k);
    c.block_has_polytope.assign(c.num_blocks, 0);
    for (int b = 0; b < c.num_blocks; ++b)
      for (int v = 0; v < kBlockVoxels && !c.block_has_polytope[b]; ++v)
        c.block_has_polytope[b] = poly.Distances(b, v) != nullptr;
  }
  // Column sums of K (docs/solver.md): x^{ii} meets λ and μ; x^{ij}, i ≠ j,
  // also one p per summand of its pair.
  c.tau_xt.assign(static_cast<size_t>(n) * n, 0.5f);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const int pair = priors.PairIndex(std::min(i, j), std::max(i, j));
      const int m = c.pair_slot_begin[pair + 1] - c.pair_slot_begin[pair];
      c.tau_xt[i * n + j] = 1.0f / static_cast<float>(2 + m);
    }
  c.sigma_lm = 1.0f / static_cast<float>(n + 1);
  return c;
}

Eigen::Vector3d ProjectSlotVoxel(const KernelContext& c, int m, int b, int v, double w,
                                 const Eigen::Vector3d& q) {
  if (!(w > 0)) return Eigen::Vector3d::Zero();
  if (const int k = c.slot_polytope[m]; k >= 0)
    if (const float* d = c.problem->polytopes().Distances(b, v))
      return w * ProjectOntoHalfSpaces(c.problem->polytopes().pairs[k].normals, d, q / w);
  const DualSlot& slot = c.slots[m];
  if (slot.ball_radius >= 0) {
    const double r = slot.ball_radius * w, len = q.norm();
    return len > r ? Eigen::Vector3d(q * (r / len)) : q;
  }
  return w * slot.shape.Project(q / w);
}

double SlotSupport(const KernelContext& c, int m, int b, int v, double w, const Eigen::Vector3d& y) {
  if (const int k = c.slot_polytope[m]; k >= 0)
    if (const float* d = c.problem->polytopes().Distances(b, v))
      return w * HalfSpaceSupport(c.problem->polytopes().pairs[k].normals, d, y);
  const DualSlot& slot = c.slots[m];
  return w * (slot.ball_radius >= 0 ? slot.ball_radius * y.norm() : slot.shape.Support(y));
}

SolverState InitialState(const KernelContext& c, bool half) {
  SolverState s;
  const int n = c.num_labels;
  const size_t nb = c.num_blocks;
  const size_t S = c.slots.size();
  s.kind = SolverKind::kMultiLabel;
  s.num_labels = n;
  s.num_slots = static_cast<int>(S);
  for (size_t b = 0; b < nb; ++b) s.block_coords.push_back(c.problem->blocks().coord(static_cast<int>(b)));
  s.x.assign(nb * n * kBlockVoxels, 0.0f);
  s.xt.assign(nb * n * n * 3 * kBlockVoxels, 0.0f);
  s.p.assign(nb * S * 3 * kBlockVoxels, 0.0f);
  s.lam.assign(nb * n * 3 * kBlockVoxels, 0.0f);
  s.mu.assign(nb * n * 3 * kBlockVoxels, 0.0f);
  for (size_t b = 0; b < nb; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      const std::uint8_t f = c.flags[b * kBlockVoxels + v];
      if (!(f & kActiveBit)) continue;
      for (int i = 0; i < n; ++i) s.x[(b * n + i) * kBlockVoxels + v] = 1.0f / n;
      for (int k = 0; k < 3; ++k)
        if (f & (1 << k))
          for (int ij = 0; ij < n * n; ++ij)
            s.xt[((b * n * n + ij) * 3 + k) * kBlockVoxels + v] = 1.0f / (n * n);
    }
  s.xbar = s.x;
  if (half) {
    s.half = true;
    s.xt_half.resize(s.xt.size());
    for (size_t k = 0; k < s.xt.size(); ++k) s.xt_half[k] = FloatToHalf(s.xt[k]);
    s.p_half.assign(s.p.size(), 0);
    std::vector<float>().swap(s.xt);
    std::vector<float>().swap(s.p);
  }
  return s;
}

void SetInitialPrimal(const KernelContext& c, const std::vector<float>& soft, SolverState* s) {
  const int n = c.num_labels;
  const size_t nb = c.num_blocks;
  if (soft.size() != nb * n * kBlockVoxels)
    throw ValueError(fmt::format("SolverOptions.initial_primal has {} values but the problem needs "
                                 "{} ({} blocks x {} labels x {})",
                                 soft.size(), nb * n * kBlockVoxels, nb, n, kBlockVoxels));
  // Normalised copy, active voxels only (inactive ones stay 0 as in InitialState).
  std::vector<float> x(soft.size(), 0.0f);
  for (size_t b = 0; b < nb; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      if (!(c.flags[b * kBlockVoxels + v] & kActiveBit)) continue;
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const float xi = soft[(b * n + i) * kBlockVoxels + v];
        if (!std::isfinite(xi) || xi < 0)
          throw ValueError(fmt::format("SolverOptions.initial_primal: block {} voxel {} label {} "
                                       "= {} must be finite and >= 0", b, v, i, xi));
        sum += xi;
      }
      if (!(sum > 0))
        throw ValueError(fmt::format("SolverOptions.initial_primal: block {} voxel {} has all "
                                     "labels 0", b, v));
      for (int i = 0; i < n; ++i)
        x[(b * n + i) * kBlockVoxels + v] =
            static_cast<float>(soft[(b * n + i) * kBlockVoxels + v] / sum);
    }
  if (s->kind == SolverKind::kTwoLabel) {
    for (size_t b = 0; b < nb; ++b)
      for (int v = 0; v < kBlockVoxels; ++v)
        s->x[b * kBlockVoxels + v] = x[(b * 2 + 1) * kBlockVoxels + v];
    s->xbar = s->x;
    return;
  }
  s->x = x;
  s->xbar = x;
  const int stride[3] = {1, 8, 64};
  for (size_t b = 0; b < nb; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      const std::uint8_t f = c.flags[b * kBlockVoxels + v];
      if (!(f & kActiveBit)) continue;
      const int l[3] = {v % 8, (v / 8) % 8, v / 64};
      for (int k = 0; k < 3; ++k) {
        if (!(f & (1 << k))) continue;
        size_t nbk = b;
        int nv = v + stride[k];
        if (l[k] == 7) nbk = static_cast<size_t>(c.neighbours[b][k]), nv = v - 7 * stride[k];
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            const float value =
                x[(b * n + i) * kBlockVoxels + v] * x[(nbk * n + j) * kBlockVoxels + nv];
            const size_t at = ((b * n * n + i * n + j) * 3 + k) * kBlockVoxels + v;
            if (s->half) {
              s->xt_half[at] = FloatToHalf(value);
            } else {
              s->xt[at] = value;
            }
          }
      }
    }
}

}  // namespace semrec
