// Zero-mean normalised cross-correlation (ZNCC), the photo-consistency
// measure of the plane sweep (cost = 1 - ZNCC): invariant to an affine
// brightness change a * I + b (a > 0), 1 for identical patches.
//
//   FloatImage z = ZnccMap(left, right, 7);   // per pixel, 7x7 windows, box filters
//   float c = 1.0f - z.at(x, y);               // plane-sweep cost
//   double r = PatchZncc(patch_a, patch_b);    // direct formula, one pair of patches
#pragma once

#include <vector>

#include "engine/image/image.h"

namespace semrec {

// ZNCC of the window_px x window_px windows centred at every pixel of two
// one-channel images of the same size, from window means of I, J, I², J², IJ
// (box filters, borders reflected), the same arithmetic as the sweep.
// Pixels where either window has variance below 1e-10 get 0. Channel "zncc".
// Throws ValueError for different sizes, several channels or a window that
// is even, < 3 or larger than the image.
FloatImage ZnccMap(const FloatImage& a, const FloatImage& b, int window_px);

// ZNCC of two patches of equal size (any layout), by the direct formula
// sum((a - mean a)(b - mean b)) / sqrt(sum (a - mean a)² sum (b - mean b)²);
// 0 when either patch is constant. Throws ValueError for unequal or empty sizes.
double PatchZncc(const std::vector<float>& a, const std::vector<float>& b);

}  // namespace semrec
