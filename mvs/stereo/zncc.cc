#include "mvs/stereo/zncc.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "engine/core/errors.h"
#include "mvs/stereo/zncc_cv.h"

namespace semrec {
namespace stereo_detail {

WindowStats ReferenceStats(const cv::Mat& image, int window_px, double min_std) {
  CV_Assert(image.type() == CV_32F);
  cv::Mat sq = image.mul(image);
  WindowStats s;
  cv::Mat mean_sq;
  const cv::Size k(window_px, window_px);
  cv::boxFilter(image, s.mean, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  cv::boxFilter(sq, mean_sq, CV_32F, k, cv::Point(-1, -1), true, cv::BORDER_REFLECT_101);
  s.inv_std.create(image.size(), CV_32F);
  const float min_var = std::max(kMinVariance, static_cast<float>(min_std * min_std));
  for (int y = 0; y < image.rows; ++y) {
    const float* m = s.mean.ptr<float>(y);
    const float* m2 = mean_sq.ptr<float>(y);
    float* out = s.inv_std.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      const float var = m2[x] - m[x] * m[x];
      out[x] = var > min_var ? 1.0f / std::sqrt(var) : 0.0f;
    }
  }
  return s;
}

namespace {

// Reflect-101 index (OpenCV's default border): -1 -> 1, n -> n - 2.
inline int Reflect101(int i, int n) {
  if (n == 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * n - 2 - i;
  return i;
}

}  // namespace

void WindowMoments(const cv::Mat& ref, const cv::Mat& other, int window_px, cv::Mat* products,
                   cv::Mat* moments) {
  const int rows = other.rows, cols = other.cols, r = window_px / 2, n3 = 3 * cols;
  // Both planar per row (J | J² | IJ): every pass below reads and writes with
  // stride 1, and the products and column sums vectorise.
  products->create(rows, n3, CV_32F);
  moments->create(rows, n3, CV_32F);
  for (int y = 0; y < rows; ++y) {
    const float* i = ref.ptr<float>(y);
    const float* j = other.ptr<float>(y);
    float* p = products->ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      p[x] = j[x];
      p[cols + x] = j[x] * j[x];
      p[2 * cols + x] = i[x] * j[x];
    }
  }
  // Separable box filter in float with borders reflected (as cv::boxFilter's
  // BORDER_REFLECT_101): a running column sum (vectorised along the row),
  // then a running row sum. Its own float code is faster than OpenCV's
  // double-precision sums and its cost does not grow with the window.
  std::vector<float> col(n3, 0.0f);
  // The column sums of one channel with r reflected values on either side.
  const int padded_cols = cols + 2 * r;
  std::vector<float> padded(3 * static_cast<size_t>(padded_cols));
  for (int dy = -r; dy <= r; ++dy) {
    const float* p = products->ptr<float>(Reflect101(dy, rows));
    for (int k = 0; k < n3; ++k) col[k] += p[k];
  }
  const float scale = 1.0f / static_cast<float>(window_px * window_px);
  for (int y = 0; y < rows; ++y) {
    if (y > 0) {
      const float* add = products->ptr<float>(Reflect101(y + r, rows));
      const float* sub = products->ptr<float>(Reflect101(y - r - 1, rows));
      for (int k = 0; k < n3; ++k) col[k] += add[k] - sub[k];
    }
    for (int c = 0; c < 3; ++c) {
      const float* src = col.data() + static_cast<size_t>(c) * cols;
      float* dst = padded.data() + static_cast<size_t>(c) * padded_cols;
      std::copy(src, src + cols, dst + r);
      for (int x = -r; x < 0; ++x) dst[x + r] = src[Reflect101(x, cols)];
      for (int x = cols; x < cols + r; ++x) dst[x + r] = src[Reflect101(x, cols)];
    }
    // The three running sums, one chain each, in the order the windows slide
    // (the same additions, in the same order, as one channel at a time).
    const float* q0 = padded.data();
    const float* q1 = q0 + padded_cols;
    const float* q2 = q1 + padded_cols;
    float s0 = 0, s1 = 0, s2 = 0;
    for (int k = 0; k < window_px; ++k) {
      s0 += q0[k];
      s1 += q1[k];
      s2 += q2[k];
    }
    float* out = moments->ptr<float>(y);
    out[0] = s0 * scale;
    out[cols] = s1 * scale;
    out[2 * cols] = s2 * scale;
    for (int x = 1; x < cols; ++x) {
      const int a = x + window_px - 1, b = x - 1;
      s0 += q0[a] - q0[b];
      s1 += q1[a] - q1[b];
      s2 += q2[a] - q2[b];
      out[x] = s0 * scale;
      out[cols + x] = s1 * scale;
      out[2 * cols + x] = s2 * scale;
    }
  }
}

}  // namespace stereo_detail

FloatImage ZnccMap(const FloatImage& a, const FloatImage& b, int window_px) {
  if (a.width != b.width || a.height != b.height || a.channels() != 1 || b.channels() != 1)
    throw ValueError(fmt::format("ZnccMap: images must be one-channel and of one size, got "
                                 "{}x{}x{} and {}x{}x{}",
                                 a.width, a.height, a.channels(), b.width, b.height, b.channels()));
  if (window_px < 3 || window_px % 2 == 0 || window_px > a.width || window_px > a.height)
    throw ValueError(fmt::format("ZnccMap: window_px = {} must be odd, >= 3 and fit the {}x{} image",
                                 window_px, a.width, a.height));
  const cv::Mat ia(a.height, a.width, CV_32F, const_cast<float*>(a.data.data()));
  const cv::Mat ib(b.height, b.width, CV_32F, const_cast<float*>(b.data.data()));
  const stereo_detail::WindowStats s = stereo_detail::ReferenceStats(ia, window_px, 0.0);
  cv::Mat products, moments;
  stereo_detail::WindowMoments(ia, ib, window_px, &products, &moments);
  FloatImage out(a.width, a.height, {"zncc"});
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      out.at(x, y) = stereo_detail::ZnccFromMoments(s.mean.at<float>(y, x),
                                                    s.inv_std.at<float>(y, x),
                                                    moments.ptr<float>(y) + x, a.width);
  return out;
}

double PatchZncc(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty())
    throw ValueError(fmt::format("PatchZncc: patches of {} and {} values", a.size(), b.size()));
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(a.size());
  mb /= static_cast<double>(b.size());
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (saa <= 0 || sbb <= 0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

}  // namespace semrec
