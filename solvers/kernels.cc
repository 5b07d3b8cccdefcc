// The energy evaluation of the multi-label Chambolle–Pock iteration and the
// choice of the pass implementation (block_passes.inc; docs/solver.md has the
// derivation). Each pass writes only its own block and reads neighbours'
// values written by the previous pass, so blocks run in any order on any
// thread with identical results.

#include <cstdlib>
#if defined(__x86_64__)
#include <cpuid.h>
#endif

#include "solvers/block_passes.h"
#include "solvers/kernel_context.h"

namespace semrec {

#if defined(__x86_64__)
// F16C from CPUID leaf 1 (ECX bit 29): clang 14's __builtin_cpu_supports
// does not know "f16c".
namespace {
bool CpuHasF16c() {
  unsigned a = 0, b = 0, c = 0, d = 0;
  return __get_cpuid(1, &a, &b, &c, &d) != 0 && (c & bit_F16C) != 0;
}
}  // namespace
#endif

bool UseAvx2Passes() {
#if defined(__x86_64__)
  static const bool use = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                          CpuHasF16c() &&
                          std::getenv("SEMREC_SOLVER_BASELINE") == nullptr;
  return use;
#else
  return false;
#endif
}

bool UseAvx512Passes() {
#if defined(__x86_64__)
  static const bool use = UseAvx2Passes() && __builtin_cpu_supports("avx512f") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512bw") && std::getenv("SEMREC_SOLVER_AVX2") == nullptr;
  return use;
#else
  return false;
#endif
}

void PrimalLabelPass(const KernelContext& c, float theta, SolverState* s, int b) {
  if (UseAvx512Passes()) passes_avx512::PrimalLabelPass(c, theta, s, b);
  else if (UseAvx2Passes()) passes_avx2::PrimalLabelPass(c, theta, s, b);
  else passes_baseline::PrimalLabelPass(c, theta, s, b);
}

void TransitionDualPass(const KernelContext& c, float theta, SolverState* s, int b) {
  if (UseAvx512Passes()) passes_avx512::TransitionDualPass(c, theta, s, b);
  else if (UseAvx2Passes()) passes_avx2::TransitionDualPass(c, theta, s, b);
  else passes_baseline::TransitionDualPass(c, theta, s, b);
}

BlockEnergy EvaluateBlock(const KernelContext& c, const SolverState& s, int b) {
  if (UseAvx512Passes()) return passes_avx512::EvaluateBlock(c, s, b);
  if (UseAvx2Passes()) return passes_avx2::EvaluateBlock(c, s, b);
  return passes_baseline::EvaluateBlock(c, s, b);
}

}  // namespace semrec
