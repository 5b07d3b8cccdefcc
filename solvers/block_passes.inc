// The two iteration passes of the multi-label solver, vectorised across the
// 512 voxels of a block (docs/solver.md, "Kernels"). Included once per
// instruction set (block_passes.cc: baseline; block_passes_avx2.cc: AVX2+FMA)
// inside a namespace of its own; the includer provides <algorithm>, <cmath>,
// <vector> and solvers/kernel_context.h.
//
// Every loop runs over v ∈ [0, 512) on contiguous component arrays, so the
// compiler turns it into SIMD code. Missing edges are masks (0/1 floats), not
// branches: x^{ij}_k, λ_k and μ_k stay exactly 0 where the +e_k edge is absent
// (every update of them is multiplied by the edge mask), so sums over them
// need no masks at all.

constexpr int V = kBlockVoxels;

inline float Clamp01(float a) { return a < 0.0f ? 0.0f : (a > 1.0f ? 1.0f : a); }

// Thread-local scratch (a block's temporaries fit in L2); never shared.
inline float* Scratch(size_t floats) {
  thread_local std::vector<float> buf;
  if (buf.size() < floats) buf.resize(floats);
  return buf.data();
}

// out[v] (+)= src at s + e_k (plus) or s − e_k (!plus); `nb` is the neighbour
// block's array across that face (nullptr: 0 there). One vector loop over the
// interior, then the 64 voxels of the face.
template <bool kAccumulate, int K, bool kPlus>
void ShiftedT(float* __restrict out, const float* __restrict here, const float* __restrict nb) {
  constexpr int st = 1 << (3 * K);
  auto put = [&](int v, float val) {
    if constexpr (kAccumulate) out[v] += val; else out[v] = val;
  };
  // Runs of `len` voxels starting at `dst` that come from src + dst ± st.
  auto run = [&](int dst, const float* src, int len) {
    if (src) for (int t = 0; t < len; ++t) put(dst + t, src[dst + t]);
    else for (int t = 0; t < len; ++t) put(dst + t, 0.0f);
  };
  if constexpr (K == 0) {  // along x the face is every 8th voxel
    if constexpr (kPlus) {
      for (int v = 0; v < V - 1; ++v) put(v, (v & 7) != 7 ? here[v + 1] : 0.0f);
      for (int r = 0; r < 64; ++r) put(r * 8 + 7, nb ? nb[r * 8] : 0.0f);
    } else {
      for (int v = 1; v < V; ++v) put(v, (v & 7) != 0 ? here[v - 1] : 0.0f);
      for (int r = 0; r < 64; ++r) put(r * 8, nb ? nb[r * 8 + 7] : 0.0f);
    }
  } else {
    constexpr int slab = K == 1 ? 64 : 512;  // the face is 8 runs (y) or 1 run (z)
    for (int o = 0; o < V; o += slab) {
      if constexpr (kPlus) {
        run(o, here + st, slab - st);
        run(o + slab - st, nb ? nb - (slab - st) : nullptr, st);
      } else {
        run(o + st, here - st, slab - st);
        run(o, nb ? nb + (slab - st) : nullptr, st);
      }
    }
  }
}

template <bool kAccumulate>
void Shifted(float* out, const float* here, const float* nb, int k, bool plus) {
  if (plus) {
    if (k == 0) ShiftedT<kAccumulate, 0, true>(out, here, nb);
    else if (k == 1) ShiftedT<kAccumulate, 1, true>(out, here, nb);
    else ShiftedT<kAccumulate, 2, true>(out, here, nb);
  } else {
    if (k == 0) ShiftedT<kAccumulate, 0, false>(out, here, nb);
    else if (k == 1) ShiftedT<kAccumulate, 1, false>(out, here, nb);
    else ShiftedT<kAccumulate, 2, false>(out, here, nb);
  }
}

// Euclidean projection onto the simplex, per voxel, without sorting:
// x_i = max(y_i − t, 0) with t = max_k t_k, t_k = (Σ_{j: y_j ≥ y_k} y_j − 1) /
// |{j: y_j ≥ y_k}|. Why: Σ_j max(y_j − t_k, 0) ≥ Σ_{j: y_j ≥ y_k} (y_j − t_k) = 1,
// so t_k ≤ t* (that sum falls in t), and for y_k the smallest entry above t*
// the inequality is an equality, so t_k = t*.
void SimplexCandidate(const float* __restrict ya, const float* __restrict yj,
                      float* __restrict sum, float* __restrict count) {
  for (int v = 0; v < V; ++v) {
    const bool in = yj[v] >= ya[v];
    sum[v] += in ? yj[v] : 0.0f;
    count[v] += in ? 1.0f : 0.0f;
  }
}

// y is n component arrays of V floats; tmp holds 3 V floats.
void ProjectSimplexBlock(float* __restrict y, int n, float* __restrict tmp) {
  float* __restrict t = tmp;
  float* __restrict sum = tmp + V;
  float* __restrict count = tmp + 2 * V;
  for (int v = 0; v < V; ++v) t[v] = -3.0e38f;
  for (int a = 0; a < n; ++a) {
    for (int v = 0; v < V; ++v) sum[v] = 0.0f, count[v] = 0.0f;
    for (int j = 0; j < n; ++j) SimplexCandidate(y + a * V, y + j * V, sum, count);
    for (int v = 0; v < V; ++v) t[v] = std::max(t[v], (sum[v] - 1.0f) / count[v]);
  }
  for (int i = 0; i < n; ++i)
    for (int v = 0; v < V; ++v) y[i * V + v] = std::max(y[i * V + v] - t[v], 0.0f);
}

// The x^{ij}, x^{ji} steps of one pair on one axis (fused with their row and
// column sums and the p step): kSingle: pk is the pair's only summand,
// updated in place; else pk is Σ_m p_m (read only) and dq receives the step.
template <bool kSingle>
void PairStep(float* __restrict tij, float* __restrict tji, const float* __restrict li,
              const float* __restrict lj, const float* __restrict mi, const float* __restrict mj,
              float* __restrict ri, float* __restrict rj, float* __restrict ci,
              float* __restrict cj, const float* __restrict e, float* __restrict pk,
              float* __restrict dq, float sij, float sji, float theta) {
  for (int v = 0; v < V; ++v) {
    const float pv = pk[v];
    const float oij = tij[v], oji = tji[v];
    const float nij = Clamp01(oij - sij * (pv - li[v] - mj[v])) * e[v];
    const float nji = Clamp01(oji - sji * (-pv - lj[v] - mi[v])) * e[v];
    tij[v] = nij;
    tji[v] = nji;
    const float bij = nij + theta * (nij - oij);
    const float bji = nji + theta * (nji - oji);
    ri[v] += bij;
    cj[v] += bij;
    rj[v] += bji;
    ci[v] += bji;
    if constexpr (kSingle) pk[v] = pv + 0.5f * (bij - bji);
    else dq[v] = 0.5f * (bij - bji);
  }
}

void AddTo(float* __restrict a, const float* __restrict b) {
  for (int v = 0; v < V; ++v) a[v] += b[v];
}

void DiagonalStep(float* __restrict t, const float* __restrict li, const float* __restrict mi,
                  float* __restrict ri, float* __restrict ci, const float* __restrict e,
                  float step, float theta) {
  for (int v = 0; v < V; ++v) {
    const float old = t[v];
    const float nw = Clamp01(old + step * (li[v] + mi[v])) * e[v];
    t[v] = nw;
    const float bar = nw + theta * (nw - old);
    ri[v] = bar;
    ci[v] = bar;
  }
}

void DualStep(float* __restrict li, float* __restrict mi, const float* __restrict xi,
              const float* __restrict xn, const float* __restrict ri, const float* __restrict ci,
              const float* __restrict e, float sig) {
  for (int v = 0; v < V; ++v) {
    li[v] += sig * e[v] * (xi[v] - ri[v]);
    mi[v] += sig * e[v] * (xn[v] - ci[v]);
  }
}

void BallProject(float* __restrict q0, float* __restrict q1, float* __restrict q2,
                 const float* __restrict w, float r0) {
  for (int v = 0; v < V; ++v) {
    const float r = w ? r0 * w[v] : r0;
    const float len2 = q0[v] * q0[v] + q1[v] * q1[v] + q2[v] * q2[v];
    const float f = len2 > r * r ? r / std::sqrt(std::max(len2, 1e-30f)) : 1.0f;
    q0[v] *= f, q1[v] *= f, q2[v] *= f;
  }
}

template <int NT>
void PrimalLabelPassT(const KernelContext& c, float theta, SolverState* s, int b) {
  const int n = NT > 0 ? NT : c.num_labels;
  const size_t bb = b;
  float* __restrict x = s->x.data() + bb * n * V;
  float* __restrict xb = s->xbar.data() + bb * n * V;
  const float* __restrict rho = c.problem->costs().data() + bb * n * V;
  const float* __restrict lam = s->lam.data() + bb * n * 3 * V;
  const float* mu = s->mu.data() + bb * n * 3 * V;
  const std::uint8_t* __restrict fl = c.flags.data() + bb * V;
  float* __restrict y = Scratch(static_cast<size_t>(n + 5) * V);
  float* __restrict tau = y + static_cast<size_t>(n) * V;
  float* __restrict act = tau + V;
  for (int v = 0; v < V; ++v) {
    const unsigned f = fl[v];
    const int deg = static_cast<int>((f & 1) + ((f >> 1) & 1) + ((f >> 2) & 1) + ((f >> 3) & 1) +
                                     ((f >> 4) & 1) + ((f >> 5) & 1));
    tau[v] = deg > 0 ? 1.0f / static_cast<float>(deg) : 1.0f;
    act[v] = (f & kActiveBit) ? 1.0f : 0.0f;
  }
  const float* mu_nb[3];
  for (int k = 0; k < 3; ++k) {
    const int nb = c.neighbours[b][3 + k];
    mu_nb[k] = nb >= 0 ? s->mu.data() + static_cast<size_t>(nb) * n * 3 * V : nullptr;
  }
  // g_i = ρ_i + Σ_k λ^i_k(s) + Σ_k μ^i_k(s − e_k), then the gradient step.
  for (int i = 0; i < n; ++i) {
    float* __restrict g = y + static_cast<size_t>(i) * V;
    const float* l0 = lam + (i * 3 + 0) * V;
    const float* l1 = lam + (i * 3 + 1) * V;
    const float* l2 = lam + (i * 3 + 2) * V;
    for (int v = 0; v < V; ++v) g[v] = rho[i * V + v] + l0[v] + l1[v] + l2[v];
    for (int k = 0; k < 3; ++k)
      Shifted<true>(g, mu + (i * 3 + k) * V, mu_nb[k] ? mu_nb[k] + (i * 3 + k) * V : nullptr, k,
                    false);
    const float* __restrict xi = x + static_cast<size_t>(i) * V;
    for (int v = 0; v < V; ++v) g[v] = xi[v] - tau[v] * g[v];
  }
  ProjectSimplexBlock(y, n, act + V);
  for (int i = 0; i < n; ++i) {
    float* __restrict xi = x + static_cast<size_t>(i) * V;
    float* __restrict xbi = xb + static_cast<size_t>(i) * V;
    const float* __restrict yi = y + static_cast<size_t>(i) * V;
    for (int v = 0; v < V; ++v) {
      const float nw = yi[v] * act[v];
      xbi[v] = nw + theta * (nw - xi[v]);
      xi[v] = nw;
    }
  }
}

// x^{ij} step with the old duals, x̄^{ij} only in registers, then λ, μ (need
// x̄^i at s and s + e_k) and p (unprojected per axis, projected at the end).
// xt, p: this block's x^{ij} and p (in the state, or unpacked from halves).
template <int NT>
void TransitionDualPassT(const KernelContext& c, float theta, SolverState* s, int b, float* xt,
                         float* p) {
  const int n = NT > 0 ? NT : c.num_labels;
  const size_t bb = b;
  const int S = static_cast<int>(c.slots.size());
  float* lam = s->lam.data() + bb * n * 3 * V;
  float* mu = s->mu.data() + bb * n * 3 * V;
  const float* xb = s->xbar.data() + bb * n * V;
  const std::uint8_t* __restrict fl = c.flags.data() + bb * V;
  const float sig = c.sigma_lm;
  float* scratch = Scratch(static_cast<size_t>(3 * n + 3) * V);
  float* row = scratch;
  float* col = row + static_cast<size_t>(n) * V;
  float* xs = col + static_cast<size_t>(n) * V;
  float* __restrict e = xs + static_cast<size_t>(n) * V;
  float* __restrict psum = e + V;
  float* __restrict dq = psum + V;
  for (int k = 0; k < 3; ++k) {
    const std::uint8_t bit = static_cast<std::uint8_t>(1 << k);
    for (int v = 0; v < V; ++v) e[v] = (fl[v] & bit) ? 1.0f : 0.0f;
    const int nb = c.neighbours[b][k];
    for (int i = 0; i < n; ++i)
      Shifted<false>(xs + static_cast<size_t>(i) * V, xb + static_cast<size_t>(i) * V,
                     nb >= 0 ? s->xbar.data() + (static_cast<size_t>(nb) * n + i) * V : nullptr, k,
                     true);
    auto XT = [&](int i, int j) { return xt + ((i * n + j) * 3 + k) * V; };
    // Diagonal x^{ii}: cost −λ^i − μ^i; it also initialises the row/column sums.
    for (int i = 0; i < n; ++i)
      DiagonalStep(XT(i, i), lam + (i * 3 + k) * V, mu + (i * 3 + k) * V,
                   row + static_cast<size_t>(i) * V, col + static_cast<size_t>(i) * V, e,
                   c.tau_xt[i * n + i], theta);
    // Off-diagonal pairs: x^{ij} (cost +Σp − λ^i − μ^j) and x^{ji} (−Σp − λ^j − μ^i) together.
    int pair = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j, ++pair) {
        const int m0 = c.pair_slot_begin[pair], m1 = c.pair_slot_begin[pair + 1];
        if (m1 - m0 != 1) {
          for (int v = 0; v < V; ++v) psum[v] = 0.0f;
          for (int m = m0; m < m1; ++m) AddTo(psum, p + (m * 3 + k) * V);
        }
        float* __restrict tij = XT(i, j);
        float* __restrict tji = XT(j, i);
        const float* __restrict li = lam + (i * 3 + k) * V;
        const float* __restrict lj = lam + (j * 3 + k) * V;
        const float* __restrict mi = mu + (i * 3 + k) * V;
        const float* __restrict mj = mu + (j * 3 + k) * V;
        float* __restrict ri = row + static_cast<size_t>(i) * V;
        float* __restrict rj = row + static_cast<size_t>(j) * V;
        float* __restrict ci = col + static_cast<size_t>(i) * V;
        float* __restrict cj = col + static_cast<size_t>(j) * V;
        const float sij = c.tau_xt[i * n + j], sji = c.tau_xt[j * n + i];
        // One summand: p_k += ½(x̄^{ij} − x̄^{ji}) in place. Several: the
        // same step for each, the x^{ij} cost from the sum of their old values.
        if (m1 - m0 == 1) {
          PairStep<true>(tij, tji, li, lj, mi, mj, ri, rj, ci, cj, e, p + (m0 * 3 + k) * V, nullptr,
                         sij, sji, theta);
        } else {
          PairStep<false>(tij, tji, li, lj, mi, mj, ri, rj, ci, cj, e, psum, dq, sij, sji, theta);
          for (int m = m0; m < m1; ++m) AddTo(p + (m * 3 + k) * V, dq);
        }
      }
    // λ^i_k, μ^i_k ascent on the marginalisation residuals (x̄ minus row / column sums).
    for (int i = 0; i < n; ++i)
      DualStep(lam + (i * 3 + k) * V, mu + (i * 3 + k) * V, xb + static_cast<size_t>(i) * V,
               xs + static_cast<size_t>(i) * V, row + static_cast<size_t>(i) * V,
               col + static_cast<size_t>(i) * V, e, sig);
  }
  // Project every summand's q = p + ½(x̄^{ij} − x̄^{ji}) onto w_s W.
  const auto& weights = c.problem->prior_weights();
  const float* __restrict w = weights.empty() ? nullptr : weights.data() + bb * V;
  for (int m = 0; m < S; ++m) {
    const DualSlot& slot = c.slots[m];
    float* __restrict q0 = p + (m * 3 + 0) * V;
    float* __restrict q1 = p + (m * 3 + 1) * V;
    float* __restrict q2 = p + (m * 3 + 2) * V;
    if (slot.ball_radius >= 0 && !c.SlotHasPolytopes(m, b)) {
      BallProject(q0, q1, q2, w, slot.ball_radius);
      continue;
    }
    // General shapes and object-prior polytopes: exact projection, per voxel.
    for (int v = 0; v < V; ++v) {
      if (!(fl[v] & kActiveBit) || !(fl[v] & 7)) continue;
      const Eigen::Vector3d q = ProjectSlotVoxel(c, m, b, v, w ? w[v] : 1.0, {q0[v], q1[v], q2[v]});
      q0[v] = static_cast<float>(q.x()), q1[v] = static_cast<float>(q.y()), q2[v] = static_cast<float>(q.z());
    }
  }
}

// Half-precision storage: a block's x^{ij} and p are unpacked into float
// scratch (L2), the float kernels run on it, and the result is packed back
// with round-to-nearest-even; DRAM sees 2 bytes per value.
inline float* HalfScratch(size_t floats) {
  thread_local std::vector<float> buf;
  if (buf.size() < floats) buf.resize(floats);
  return buf.data();
}

inline void Unpack(const std::uint16_t* __restrict src, float* __restrict dst, size_t n) {
  size_t k = 0;
#if SEMREC_PASSES_F16C
  for (; k + 8 <= n; k += 8)
    _mm256_storeu_ps(dst + k, _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src + k))));
#endif
  for (; k < n; ++k) dst[k] = HalfToFloat(src[k]);
}

inline void Pack(const float* __restrict src, std::uint16_t* __restrict dst, size_t n) {
  size_t k = 0;
#if SEMREC_PASSES_F16C
  for (; k + 8 <= n; k += 8)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + k),
                     _mm256_cvtps_ph(_mm256_loadu_ps(src + k), _MM_FROUND_TO_NEAREST_INT));
#endif
  for (; k < n; ++k) dst[k] = FloatToHalf(src[k]);
}

// Calls f(xt, p) with float pointers to block b's x^{ij} and p; for a
// half-precision state on unpacked copies, packed back when `write`.
template <typename F>
void WithBlockArrays(const KernelContext& c, const SolverState& s, int b, bool write, F&& f) {
  const size_t nxt = static_cast<size_t>(c.num_labels) * c.num_labels * 3 * V;
  const size_t np = c.slots.size() * 3 * V;
  const size_t bb = b;
  if (!s.half) {
    f(const_cast<float*>(s.xt.data()) + bb * nxt, const_cast<float*>(s.p.data()) + bb * np);
    return;
  }
  float* xt = HalfScratch(nxt + np);
  float* p = xt + nxt;
  Unpack(s.xt_half.data() + bb * nxt, xt, nxt);
  Unpack(s.p_half.data() + bb * np, p, np);
  f(xt, p);
  if (write) {
    auto& m = const_cast<SolverState&>(s);
    Pack(xt, m.xt_half.data() + bb * nxt, nxt);
    Pack(p, m.p_half.data() + bb * np, np);
  }
}

template <typename F>
void DispatchLabels(int n, F&& f) {
  switch (n) {
    case 2: return f(std::integral_constant<int, 2>{});
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 8: return f(std::integral_constant<int, 8>{});
    default: return f(std::integral_constant<int, 0>{});
  }
}
