// Internal to mvs/stereo (includes OpenCV: never include it from a public
// header). The sweep's per-plane image warp: every output pixel samples the
// source bilinearly through a homography, borders replicated.
//
//   const double m[9] = {...};                 // output pixel -> source pixel, row-major
//   WarpBilinear(neighbour, m, rows, cols, &warped);
//
// It replaces cv::warpPerspective(src, dst, m, size, INTER_LINEAR |
// WARP_INVERSE_MAP, BORDER_REPLICATE) there, which for CV_32F runs a scalar
// remap with 1/32-pixel sample positions and was half of a frame's time
// (docs/benchmarks.md, "Plane-sweep stereo"). Here the sample point is not
// rounded, and eight pixels are computed at once with AVX2 gathers where the
// CPU has them. Both paths do the same IEEE operations in the same order, so
// their outputs are bit-identical (tested): the depth maps do not depend on
// the machine's vector unit.
#pragma once

#include <opencv2/core.hpp>

namespace semrec::stereo_detail {

// Which code computes the warp. kAuto picks kAvx2 when the CPU supports it.
enum class WarpPath { kAuto, kScalar, kAvx2 };

// True when the AVX2 path can run on this machine (x86-64 with AVX2).
bool WarpAvx2Available();

// dst (CV_32F, rows × cols) at output pixel (x, y) = src sampled bilinearly
// at (u, v) = ((m0 x + m1 y + m2) / w, (m3 x + m4 y + m5) / w), w = m6 x + m7 y + m8,
// OpenCV's pixel convention (pixel centres at integers). The sample point is
// clamped to [0, cols - 1] × [0, rows - 1] of src first (what
// BORDER_REPLICATE gives for bilinear taps), also where w ≤ 0 or the point is
// not finite; such pixels are the caller's to reject. src is CV_32F, at least
// 1 × 1. Throws ValueError for another type or an empty src; kAvx2 on a CPU
// without AVX2 throws as well.
void WarpBilinear(const cv::Mat& src, const double m[9], int rows, int cols, cv::Mat* dst,
                  WarpPath path = WarpPath::kAuto);

}  // namespace semrec::stereo_detail
