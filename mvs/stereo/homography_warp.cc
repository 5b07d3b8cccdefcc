#include "mvs/stereo/homography_warp.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "engine/core/errors.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SEMREC_WARP_X86 1
#endif

namespace semrec::stereo_detail {
namespace {

// What one output row needs: the homography's row terms in float and the
// source's clamp limits. Both paths read the same floats, so they agree.
struct RowSetup {
  float h0, h3, h6;  // coefficients of x
  float hu, hv, hw;  // m1 y + m2, m4 y + m5, m7 y + m8 (computed in double)
  float u_max, v_max;
  int x_last, y_last;  // cols - 1, rows - 1: a tap there has no right / lower neighbour
  int stride;          // floats per source row
  const float* src;
};

RowSetup SetupRow(const cv::Mat& src, const double m[9], int y) {
  RowSetup s;
  s.h0 = static_cast<float>(m[0]);
  s.h3 = static_cast<float>(m[3]);
  s.h6 = static_cast<float>(m[6]);
  s.hu = static_cast<float>(m[1] * y + m[2]);
  s.hv = static_cast<float>(m[4] * y + m[5]);
  s.hw = static_cast<float>(m[7] * y + m[8]);
  s.u_max = static_cast<float>(src.cols - 1);
  s.v_max = static_cast<float>(src.rows - 1);
  s.x_last = src.cols - 1;
  s.y_last = src.rows - 1;
  s.stride = static_cast<int>(src.step1());
  s.src = src.ptr<float>(0);
  return s;
}

// Pixels [x_begin, x_end) of one row. The clamps are written as comparisons
// so that a NaN sample point goes to 0 exactly as _mm256_max_ps sends it. On
// the last column (row) the weight of the missing neighbour is exactly 0 and
// the neighbour is the tap itself, so a sample there is the pixel's value.
void WarpRowScalar(const RowSetup& s, int x_begin, int x_end, float* out) {
  for (int x = x_begin; x < x_end; ++x) {
    const float xf = static_cast<float>(x);
    const float nu = s.h0 * xf + s.hu, nv = s.h3 * xf + s.hv, nw = s.h6 * xf + s.hw;
    float u = nu / nw, v = nv / nw;
    u = u > 0.0f ? u : 0.0f;
    u = u < s.u_max ? u : s.u_max;
    v = v > 0.0f ? v : 0.0f;
    v = v < s.v_max ? v : s.v_max;
    const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
    const int dx = x0 < s.x_last ? 1 : 0, dy = y0 < s.y_last ? s.stride : 0;
    const float ax = u - static_cast<float>(x0), ay = v - static_cast<float>(y0);
    const float* p = s.src + static_cast<ptrdiff_t>(y0) * s.stride + x0;
    const float a = p[0], b = p[dx], c = p[dy], d = p[dy + dx];
    const float top = a + ax * (b - a), bottom = c + ax * (d - c);
    out[x] = top + ay * (bottom - top);
  }
}

#ifdef SEMREC_WARP_X86
// The taps p[i] and p[i + dx] of eight pixels (dx is 1, or 0 on the last
// column). Each pair is one 64-bit load, so two 4-wide gathers of pairs
// replace two 8-wide gathers of floats (half the loads). A pixel on the last
// column loads (p[i - 1], p[i]) and takes p[i] twice, so no load reaches past
// the source; that needs two columns (one-column sources take the scalar path).
__attribute__((target("avx2"))) inline void Taps(const float* p, __m256i i, __m256i dx, __m256* left,
                                                 __m256* right) {
  const double* base = reinterpret_cast<const double*>(p);
  const __m256i j = _mm256_sub_epi32(_mm256_add_epi32(i, dx), _mm256_set1_epi32(1));
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  // The masked form with an explicit source: GCC 12 warns that the plain one's is uninitialised.
  const __m256d lo =
      _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, _mm256_castsi256_si128(j), all, 4);
  const __m256d hi =
      _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, _mm256_extracti128_si256(j, 1), all, 4);
  // lo = e0 o0 e1 o1 | e2 o2 e3 o3 (first and second float of each pair), hi for pixels 4..7.
  const __m256 l = _mm256_castpd_ps(lo), h = _mm256_castpd_ps(hi);
  const __m256 ev = _mm256_shuffle_ps(l, h, _MM_SHUFFLE(2, 0, 2, 0));  // e0 e1 e4 e5 | e2 e3 e6 e7
  const __m256 od = _mm256_shuffle_ps(l, h, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 e = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(ev), _MM_SHUFFLE(3, 1, 2, 0)));
  const __m256 o = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(od), _MM_SHUFFLE(3, 1, 2, 0)));
  *left = _mm256_blendv_ps(o, e, _mm256_castsi256_ps(_mm256_cmpgt_epi32(dx, _mm256_setzero_si256())));
  *right = o;
}

// Eight pixels at a time; the same operations as WarpRowScalar, lane by lane.
// Neither path may fuse a multiply and an add: the file is compiled with
// -ffp-contract=off (mvs/stereo/sources.cmake), which also holds under
// -march=native, where GCC would otherwise contract the scalar path and its
// vector intrinsics (plain vector arithmetic) alike.
__attribute__((target("avx2"))) void WarpRowAvx2(const RowSetup& s, int cols, float* out) {
  const __m256 h0 = _mm256_set1_ps(s.h0), h3 = _mm256_set1_ps(s.h3), h6 = _mm256_set1_ps(s.h6);
  const __m256 hu = _mm256_set1_ps(s.hu), hv = _mm256_set1_ps(s.hv), hw = _mm256_set1_ps(s.hw);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 u_max = _mm256_set1_ps(s.u_max), v_max = _mm256_set1_ps(s.v_max);
  const __m256i x_last = _mm256_set1_epi32(s.x_last), y_last = _mm256_set1_epi32(s.y_last);
  const __m256i stride = _mm256_set1_epi32(s.stride), one = _mm256_set1_epi32(1);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int x = 0;
  for (; x + 8 <= cols; x += 8) {
    const __m256 xf = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(x), iota));
    const __m256 nu = _mm256_add_ps(_mm256_mul_ps(h0, xf), hu);
    const __m256 nv = _mm256_add_ps(_mm256_mul_ps(h3, xf), hv);
    const __m256 nw = _mm256_add_ps(_mm256_mul_ps(h6, xf), hw);
    __m256 u = _mm256_div_ps(nu, nw), v = _mm256_div_ps(nv, nw);
    u = _mm256_min_ps(_mm256_max_ps(u, zero), u_max);
    v = _mm256_min_ps(_mm256_max_ps(v, zero), v_max);
    const __m256i x0 = _mm256_cvttps_epi32(_mm256_floor_ps(u));
    const __m256i y0 = _mm256_cvttps_epi32(_mm256_floor_ps(v));
    const __m256i dx = _mm256_and_si256(_mm256_cmpgt_epi32(x_last, x0), one);
    const __m256i dy = _mm256_and_si256(_mm256_cmpgt_epi32(y_last, y0), stride);
    const __m256 ax = _mm256_sub_ps(u, _mm256_cvtepi32_ps(x0));
    const __m256 ay = _mm256_sub_ps(v, _mm256_cvtepi32_ps(y0));
    const __m256i i00 = _mm256_add_epi32(_mm256_mullo_epi32(y0, stride), x0);
    const __m256i i10 = _mm256_add_epi32(i00, dy);
    __m256 a, b, c, d;
    Taps(s.src, i00, dx, &a, &b);
    Taps(s.src, i10, dx, &c, &d);
    const __m256 top = _mm256_add_ps(a, _mm256_mul_ps(ax, _mm256_sub_ps(b, a)));
    const __m256 bottom = _mm256_add_ps(c, _mm256_mul_ps(ax, _mm256_sub_ps(d, c)));
    _mm256_storeu_ps(out + x, _mm256_add_ps(top, _mm256_mul_ps(ay, _mm256_sub_ps(bottom, top))));
  }
  // GCC 12 leaves out the vzeroupper before the tail call below, and SSE code
  // that runs with dirty upper halves took twice as long on this project's
  // machines (the whole sweep, measured): clear them by hand.
  _mm256_zeroupper();
  WarpRowScalar(s, x, cols, out);
}
#endif

}  // namespace

bool WarpAvx2Available() {
#ifdef SEMREC_WARP_X86
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

void WarpBilinear(const cv::Mat& src, const double m[9], int rows, int cols, cv::Mat* dst,
                  WarpPath path) {
  if (src.type() != CV_32F || src.empty())
    throw ValueError(fmt::format("WarpBilinear: source must be a non-empty one-channel float "
                                 "image (type {}, {}x{})",
                                 src.type(), src.cols, src.rows));
  if (rows < 0 || cols < 0)
    throw ValueError(fmt::format("WarpBilinear: output size {}x{} is negative", cols, rows));
  // The gather indices are 32-bit, and cols - 1 and rows - 1 must be exact
  // in float (the clamp limits): beyond 2^24 they round up, past the image.
  if (static_cast<double>(src.rows) * static_cast<double>(src.step1()) > 2147483647.0 || src.cols > (1 << 24) ||
      src.rows > (1 << 24))
    throw ValueError(fmt::format("WarpBilinear: source of {}x{} is too large", src.cols, src.rows));
  const bool avx2 = (path == WarpPath::kAvx2 || (path == WarpPath::kAuto && WarpAvx2Available())) &&
                    src.cols >= 2;  // see Taps
  if (path == WarpPath::kAvx2 && !WarpAvx2Available())
    throw ValueError("WarpBilinear: the AVX2 path was asked for on a CPU without AVX2");
  dst->create(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y) {
    const RowSetup s = SetupRow(src, m, y);
    float* out = dst->ptr<float>(y);
#ifdef SEMREC_WARP_X86
    if (avx2) {
      WarpRowAvx2(s, cols, out);
      continue;
    }
#endif
    (void)avx2;
    WarpRowScalar(s, 0, cols, out);
  }
}

}  // namespace semrec::stereo_detail
