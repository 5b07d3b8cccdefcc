#include "solvers/solver.h"

#include <chrono>
#include <ctime>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "engine/core/errors.h"
#include "engine/core/log.h"
#include "solvers/kernel_context.h"
#include "solvers/solver_state.h"

namespace semrec {
namespace {

using Clock = std::chrono::steady_clock;

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Argmax of the soft labels (ties to the lower label), 0 for inactive voxels.
std::uint16_t ArgmaxLabel(const SolverState& s, bool two, int n, size_t b, int v) {
  if (two) return s.x[b * kBlockVoxels + v] > 1.0f - s.x[b * kBlockVoxels + v] ? 1 : 0;
  std::uint16_t best = 0;
  const float* x = s.x.data() + b * n * kBlockVoxels + v;
  for (int i = 1; i < n; ++i)
    if (x[i * kBlockVoxels] > x[best * kBlockVoxels]) best = static_cast<std::uint16_t>(i);
  return best;
}

void ValidateResume(const SolverState& s, const KernelContext& c, SolverKind kind, bool half,
                    const std::filesystem::path& path) {
  if (s.half != half)
    throw FormatError(path, fmt::format("checkpoint stores {} precision but the options ask for {} "
                                        "(half_precision_storage)", s.half ? "half" : "single",
                                        half ? "half" : "single"));
  if (s.kind != kind || s.num_labels != c.num_labels ||
      s.num_slots != static_cast<int>(c.slots.size()))
    throw FormatError(path, fmt::format("checkpoint (kind {}, {} labels, {} dual slots) does not "
                                        "fit the problem (kind {}, {} labels, {} dual slots)",
                                        static_cast<int>(s.kind), s.num_labels, s.num_slots,
                                        static_cast<int>(kind), c.num_labels, c.slots.size()));
  if (static_cast<int>(s.block_coords.size()) != c.num_blocks)
    throw FormatError(path, fmt::format("checkpoint has {} blocks, the problem {}",
                                        s.block_coords.size(), c.num_blocks));
  for (int b = 0; b < c.num_blocks; ++b)
    if (s.block_coords[b] != c.problem->blocks().coord(b))
      throw FormatError(path, fmt::format("checkpoint block {} differs from the problem's", b));
}

}  // namespace

LabelingSolution Solve(const SolverOptions& options, const LabelingProblem& problem,
                       SolverSummary* summary) {
  std::string why;
  if (!options.Check(&why)) throw ValueError("solver options: " + why);
  if (!problem.Check(&why)) throw ValueError("labeling problem: " + why);
  const auto start = Clock::now();
  const KernelContext ctx = BuildKernelContext(problem);
  const bool two = options.two_label_fast_path && problem.num_labels() == 2;
  const SolverKind kind = two ? SolverKind::kTwoLabel : SolverKind::kMultiLabel;
  const bool half = options.half_precision_storage && !two;
  SolverState state;
  if (!options.resume_from.empty()) {
    state = ReadCheckpoint(options.resume_from);
    ValidateResume(state, ctx, kind, half, options.resume_from);
  } else {
    state = two ? TwoLabelInitialState(ctx) : InitialState(ctx, half);
    if (!options.initial_primal.empty()) SetInitialPrimal(ctx, options.initial_primal, &state);
  }
  SolverSummary sum;
  sum.start_iteration = state.iteration;
  sum.num_voxels = problem.num_active_voxels();
  sum.num_labels = problem.num_labels();
  sum.state_bytes = state.Bytes();
  const float theta = static_cast<float>(options.relaxation_theta);
  const int nb = ctx.num_blocks;

  tbb::task_arena arena(options.num_threads > 0 ? options.num_threads
                                                : tbb::task_arena::automatic);
  auto for_blocks = [&](auto&& body) {
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(0, nb, 1), [&](const tbb::blocked_range<int>& r) {
        for (int b = r.begin(); b != r.end(); ++b) body(b);
      });
    });
  };
  std::vector<std::uint16_t> last_labels;  // argmax at the previous evaluation
  int stable_checks = 0;
  auto evaluate = [&]() {
    std::vector<BlockEnergy> per_block(nb);
    for_blocks([&](int b) {
      per_block[b] = two ? TwoLabelEvaluateBlock(ctx, state, b) : EvaluateBlock(ctx, state, b);
    });
    IterationSummary it;  // summed in block order: deterministic
    for (const auto& e : per_block) {
      it.primal_energy += e.primal;
      it.dual_energy += e.dual;
      it.max_residual = std::max(it.max_residual, e.residual);
    }
    it.iteration = state.iteration;
    // Label changes since the previous evaluation (per block, summed in order).
    std::vector<std::int64_t> changed(nb, 0);
    const bool first = last_labels.empty();
    if (first) last_labels.assign(static_cast<size_t>(nb) * kBlockVoxels, 0);
    for_blocks([&](int b) {
      for (int v = 0; v < kBlockVoxels; ++v) {
        const size_t k = static_cast<size_t>(b) * kBlockVoxels + v;
        if (!(ctx.flags[k] & kActiveBit)) continue;
        const std::uint16_t l = ArgmaxLabel(state, two, problem.num_labels(), b, v);
        changed[b] += l != last_labels[k];
        last_labels[k] = l;
      }
    });
    if (!first) {
      it.labels_changed = 0;
      for (auto c : changed) it.labels_changed += c;
    }
    it.relative_gap = (it.primal_energy - it.dual_energy) /
                      std::max({std::abs(it.primal_energy), std::abs(it.dual_energy), 1e-12});
    it.elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    sum.history.push_back(it);
    if (options.progress_callback) options.progress_callback(it);
    return it;
  };
  auto checkpoint = [&]() {
    WriteCheckpoint(options.checkpoint_path, state);
    if (options.checkpoint_callback) options.checkpoint_callback(state.iteration, options.checkpoint_path);
  };

  sum.termination = TerminationType::kIterationLimit;
  while (true) {
    if (options.cancel_flag && options.cancel_flag->load()) {
      evaluate();
      if (!options.checkpoint_path.empty()) checkpoint();
      sum.termination = TerminationType::kCancelled;
      sum.message = options.checkpoint_path.empty()
                        ? "cancelled"
                        : "cancelled; state saved to " + options.checkpoint_path.string();
      break;
    }
    if (state.iteration >= options.max_iterations) {
      if (sum.history.empty() || sum.history.back().iteration != state.iteration) evaluate();
      break;
    }
    const auto t0 = Clock::now();
    const double cpu0 = ProcessCpuSeconds();
    if (two) {
      for_blocks([&](int b) { TwoLabelPrimalPass(ctx, theta, &state, b); });
      for_blocks([&](int b) { TwoLabelDualPass(ctx, &state, b); });
    } else {
      for_blocks([&](int b) { PrimalLabelPass(ctx, theta, &state, b); });
      for_blocks([&](int b) { TransitionDualPass(ctx, theta, &state, b); });
    }
    sum.iteration_time_s += std::chrono::duration<double>(Clock::now() - t0).count();
    sum.iteration_cpu_time_s += ProcessCpuSeconds() - cpu0;
    ++state.iteration;
    if (options.checkpoint_interval > 0 && state.iteration % options.checkpoint_interval == 0)
      checkpoint();
    if (state.iteration % options.check_interval == 0) {
      const IterationSummary it = evaluate();
      if (it.relative_gap <= options.gap_tolerance && it.max_residual <= options.residual_tolerance) {
        sum.termination = TerminationType::kConverged;
        break;
      }
      stable_checks = it.labels_changed == 0 ? stable_checks + 1 : 0;
      if (options.stable_label_checks > 0 && stable_checks >= options.stable_label_checks) {
        sum.termination = TerminationType::kConverged;
        sum.message = fmt::format("labels unchanged over {} checks", stable_checks);
        break;
      }
    }
  }
  sum.iterations = state.iteration;
  sum.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();

  LabelingSolution sol;
  const int n = problem.num_labels();
  sol.num_labels = n;
  const size_t nv = static_cast<size_t>(nb) * kBlockVoxels;
  sol.labels.assign(nv, 0);
  sol.soft.assign(nv * n, 0.0f);
  for (int b = 0; b < nb; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      const size_t k = static_cast<size_t>(b) * kBlockVoxels + v;
      if (!(ctx.flags[k] & kActiveBit)) continue;
      float best = -1;
      for (int i = 0; i < n; ++i) {
        const float xi = two ? (i == 1 ? state.x[k] : 1.0f - state.x[k])
                             : state.x[(static_cast<size_t>(b) * n + i) * kBlockVoxels + v];
        sol.soft[(static_cast<size_t>(b) * n + i) * kBlockVoxels + v] = xi;
        if (xi > best) best = xi, sol.labels[k] = static_cast<std::uint16_t>(i);
      }
    }
  if (summary) *summary = std::move(sum);
  return sol;
}

double LabelingEnergy(const LabelingProblem& problem, const std::vector<std::uint16_t>& labels) {
  const KernelContext ctx = BuildKernelContext(problem);
  const int n = problem.num_labels();
  const auto& weights = problem.prior_weights();
  SEMREC_CHECK(labels.size() == static_cast<size_t>(ctx.num_blocks) * kBlockVoxels,
               "labels has {} entries for {} blocks", labels.size(), ctx.num_blocks);
  const int stride[3] = {1, 8, 64};
  double e = 0;
  for (int b = 0; b < ctx.num_blocks; ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      const size_t k = static_cast<size_t>(b) * kBlockVoxels + v;
      if (!(ctx.flags[k] & kActiveBit)) continue;
      const int a = labels[k];
      SEMREC_CHECK(a < n, "label {} out of range", a);
      e += problem.costs()[(static_cast<size_t>(b) * n + a) * kBlockVoxels + v];
      // y^{ij} per pair at this voxel: only pairs (a, c) with c a neighbour's label.
      std::vector<std::pair<int, Eigen::Vector3d>> ys;
      for (int d = 0; d < 3; ++d) {
        if (!(ctx.flags[k] & (1 << d))) continue;
        const int l = (v >> (3 * d)) & 7;
        const int nb = l < 7 ? b : ctx.neighbours[b][d];
        const int nv = l < 7 ? v + stride[d] : v - 7 * stride[d];
        const int c = labels[static_cast<size_t>(nb) * kBlockVoxels + nv];
        if (c == a) continue;
        const int pair = problem.priors().PairIndex(std::min(a, c), std::max(a, c));
        auto it = std::find_if(ys.begin(), ys.end(), [&](auto& q) { return q.first == pair; });
        if (it == ys.end()) it = ys.insert(ys.end(), {pair, Eigen::Vector3d::Zero()});
        it->second[d] += a < c ? 1.0 : -1.0;
      }
      const double w = weights.empty() ? 1.0 : weights[k];
      // φ of a Minkowski sum is the sum of its summands' (slots'), polytopes included.
      for (const auto& [pair, y] : ys)
        for (int m = ctx.pair_slot_begin[pair]; m < ctx.pair_slot_begin[pair + 1]; ++m)
          e += SlotSupport(ctx, m, b, v, w, y);
    }
  return e;
}

}  // namespace semrec
