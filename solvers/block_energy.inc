// The energy evaluation of the multi-label solver, vectorised like the passes
// (block_passes.inc, whose helpers it uses); included right after it.

// E (primal), D (dual bound) and the constraint residual of one block
// (docs/solver.md, "Energies"); per-voxel terms in float, summed in double.
template <int NT>
BlockEnergy EvaluateBlockT(const KernelContext& c, const SolverState& s, int b, const float* xt,
                           const float* p) {
  const int n = NT > 0 ? NT : c.num_labels;
  const size_t bb = b;
  const float* x = s.x.data() + bb * n * V;
  const float* lam = s.lam.data() + bb * n * 3 * V;
  const float* mu = s.mu.data() + bb * n * 3 * V;
  const float* rho = c.problem->costs().data() + bb * n * V;
  const std::uint8_t* fl = c.flags.data() + bb * V;
  const auto& weights = c.problem->prior_weights();
  const float* w = weights.empty() ? nullptr : weights.data() + bb * V;
  float* g = Scratch(static_cast<size_t>(3 * n + 9) * V);
  float* row = g + static_cast<size_t>(n) * V;
  float* col = row + static_cast<size_t>(n) * V;
  float* __restrict prim = col + static_cast<size_t>(n) * V;
  float* __restrict dual = prim + V;
  float* __restrict res = dual + V;
  float* __restrict e = res + V;
  float* __restrict xs = e + V;
  float* __restrict d = xs + V;
  float* __restrict y = d + V;  // 3 V
  for (int v = 0; v < V; ++v) prim[v] = 0.0f, res[v] = 0.0f;
  // min_i (ρ^i + Σ_k λ^i_k + Σ_k μ^i_k(s − e_k)) and Σ_i ρ^i x^i.
  for (int i = 0; i < n; ++i) {
    float* __restrict gi = g + static_cast<size_t>(i) * V;
    const float* __restrict ri = rho + i * V;
    const float* __restrict xi = x + i * V;
    for (int v = 0; v < V; ++v)
      gi[v] = ri[v] + lam[(i * 3 + 0) * V + v] + lam[(i * 3 + 1) * V + v] + lam[(i * 3 + 2) * V + v];
    for (int k = 0; k < 3; ++k) {
      const int nb = c.neighbours[b][3 + k];
      Shifted<true>(gi, mu + (i * 3 + k) * V,
                    nb >= 0 ? s.mu.data() + (static_cast<size_t>(nb) * n * 3 + i * 3 + k) * V : nullptr,
                    k, false);
    }
    for (int v = 0; v < V; ++v) prim[v] += ri[v] * xi[v];
    if (i == 0) for (int v = 0; v < V; ++v) dual[v] = gi[v];
    else for (int v = 0; v < V; ++v) dual[v] = std::min(dual[v], gi[v]);
  }
  // Σ_{i<j} w φ^{ij}(x^{ij} − x^{ji}), φ of a Minkowski sum = Σ of the summands' φ.
  int pair = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++pair) {
      for (int k = 0; k < 3; ++k)
        for (int v = 0; v < V; ++v)
          y[k * V + v] = xt[((i * n + j) * 3 + k) * V + v] - xt[((j * n + i) * 3 + k) * V + v];
      for (int m = c.pair_slot_begin[pair]; m < c.pair_slot_begin[pair + 1]; ++m) {
        const DualSlot& slot = c.slots[m];
        if (slot.ball_radius >= 0 && !c.SlotHasPolytopes(m, b)) {
          const float r = slot.ball_radius;
          for (int v = 0; v < V; ++v) {
            const float len = std::sqrt(y[v] * y[v] + y[V + v] * y[V + v] + y[2 * V + v] * y[2 * V + v]);
            prim[v] += (w ? w[v] : 1.0f) * r * len;
          }
        } else {  // general shapes and object-prior polytopes, per voxel
          for (int v = 0; v < V; ++v)
            if (fl[v] & kActiveBit)
              prim[v] += static_cast<float>(SlotSupport(c, m, b, v, w ? w[v] : 1.0,
                                                        {y[v], y[V + v], y[2 * V + v]}));
        }
      }
    }
  // Σ_{k,i,j} min(0, (±Σp) − λ^i − μ^j) on +edges, and the marginalisation residual.
  for (int k = 0; k < 3; ++k) {
    const std::uint8_t bit = static_cast<std::uint8_t>(1 << k);
    for (int v = 0; v < V; ++v) e[v] = (fl[v] & bit) ? 1.0f : 0.0f;
    for (int i = 0; i < n * V; ++i) row[i] = 0.0f, col[i] = 0.0f;
    pair = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const float* __restrict tij = xt + ((i * n + j) * 3 + k) * V;
        const float* __restrict li = lam + (i * 3 + k) * V;
        const float* __restrict mj = mu + (j * 3 + k) * V;
        float* __restrict ri = row + static_cast<size_t>(i) * V;
        float* __restrict cj = col + static_cast<size_t>(j) * V;
        for (int v = 0; v < V; ++v) ri[v] += tij[v], cj[v] += tij[v];
        for (int v = 0; v < V; ++v) d[v] = 0.0f;
        if (i != j) {
          const int pr = c.problem->priors().PairIndex(std::min(i, j), std::max(i, j));
          const float sign = i < j ? 1.0f : -1.0f;
          for (int m = c.pair_slot_begin[pr]; m < c.pair_slot_begin[pr + 1]; ++m)
            for (int v = 0; v < V; ++v) d[v] += sign * p[(m * 3 + k) * V + v];
        }
        for (int v = 0; v < V; ++v) dual[v] += e[v] * std::min(0.0f, d[v] - li[v] - mj[v]);
      }
    const int nb = c.neighbours[b][k];
    for (int i = 0; i < n; ++i) {
      Shifted<false>(xs, x + i * V, nb >= 0 ? s.x.data() + (static_cast<size_t>(nb) * n + i) * V : nullptr,
                     k, true);
      const float* __restrict xi = x + i * V;
      const float* __restrict ri = row + static_cast<size_t>(i) * V;
      const float* __restrict ci = col + static_cast<size_t>(i) * V;
      for (int v = 0; v < V; ++v)
        res[v] = std::max(res[v], e[v] * std::max(std::abs(xi[v] - ri[v]), std::abs(xs[v] - ci[v])));
    }
  }
  BlockEnergy out;
  for (int v = 0; v < V; ++v) {
    if (!(fl[v] & kActiveBit)) continue;
    out.primal += prim[v];
    out.dual += dual[v];
    out.residual = std::max(out.residual, static_cast<double>(res[v]));
  }
  return out;
}

