// Internal to mvs/stereo (includes OpenCV: never include it from a public
// header). The ZNCC arithmetic on cv::Mat shared by ZnccMap and the sweep.
//
//   WindowStats s = ReferenceStats(ref, 7, 0.004);        // mean and 1/std per pixel
//   WindowMoments(ref_rows, warped, 7, &prod, &moments);  // means of J, J², IJ
//   float z = ZnccFromMoments(s.mean(y, x), s.inv_std(y, x), moments.ptr<float>(y) + x, cols);
#pragma once

#include <cmath>

#include <opencv2/core.hpp>

namespace semrec::stereo_detail {

// Variance below which a window counts as constant.
inline constexpr float kMinVariance = 1e-10f;

struct WindowStats {
  cv::Mat mean;     // CV_32F, window mean of the image
  cv::Mat inv_std;  // CV_32F, 1 / window std; 0 where std < min_std (or variance < kMinVariance)
};

// Box-filter statistics of a CV_32F image (borders reflected, BORDER_REFLECT_101).
WindowStats ReferenceStats(const cv::Mat& image, int window_px, double min_std);

// Window means (J, J², I·J) of `other` against `ref` (both CV_32F, same size)
// into *moments, borders reflected as BORDER_REFLECT_101; float running sums.
// *moments is CV_32F of rows × 3·cols, planar per row (the J means of the
// row, then its J² means, then its I·J means) so that the sweep's per-pixel
// loop reads each with stride 1; *products is scratch (CV_32F, the same planar
// layout: J, J², I·J per row).
void WindowMoments(const cv::Mat& ref, const cv::Mat& other, int window_px, cv::Mat* products,
                   cv::Mat* moments);

// ZNCC from the reference mean and 1/std and the moments (J, J², IJ) of the
// other window (m[0], m[cols], m[2·cols] in WindowMoments' planar rows); 0
// when the other window is constant or inv_std_i is 0.
inline float ZnccFromMoments(float mean_i, float inv_std_i, const float* m, int cols) {
  const float var_j = m[cols] - m[0] * m[0];
  if (!(var_j > kMinVariance) || inv_std_i == 0.0f) return 0.0f;
  const float z = (m[2 * cols] - mean_i * m[0]) * inv_std_i / std::sqrt(var_j);
  return z > 1.0f ? 1.0f : (z < -1.0f ? -1.0f : z);
}

}  // namespace semrec::stereo_detail
