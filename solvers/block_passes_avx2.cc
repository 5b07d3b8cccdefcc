// The same passes compiled for AVX2 + FMA (x86-64); used only when the CPU has them.
#include <algorithm>
#include <cstdint>
#include <cmath>
#include <type_traits>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "solvers/block_passes.h"

#if defined(__x86_64__)
#if defined(__clang__)
// clang has no #pragma GCC target; the attribute goes on every function up to
// the pop at the end of the file (clang 14 has no prefer-vector-width here).
#pragma clang attribute push(__attribute__((target("avx2,fma,f16c"))), apply_to = function)
#else
#pragma GCC target("avx2,fma,f16c")
#endif
#define SEMREC_PASSES_F16C 1  // the pragma does not define __F16C__ in GCC 12
#else
#define SEMREC_PASSES_F16C 0
#endif

namespace semrec {
namespace passes_avx2 {
namespace {
#include "solvers/block_passes.inc"
#include "solvers/block_energy.inc"
}  // namespace

#include "solvers/block_passes_entry.inc"

}  // namespace passes_avx2
}  // namespace semrec

#if defined(__x86_64__) && defined(__clang__)
#pragma clang attribute pop
#endif
