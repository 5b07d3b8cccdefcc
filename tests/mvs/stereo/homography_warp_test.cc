// The sweep's bilinear homography warp: against a double-precision direct
// formula, exact on a linear ramp (bilinear interpolation reproduces it) and
// on integer shifts, borders replicated, and the AVX2 path bit-identical to
// the scalar one, degenerate homographies included.
#include "mvs/stereo/homography_warp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include <sys/mman.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "engine/core/errors.h"

namespace semrec::stereo_detail {
namespace {

cv::Mat RandomImage(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  cv::Mat img(rows, cols, CV_32F);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) img.at<float>(y, x) = u(rng);
  return img;
}

// Bilinear sample in double at (u, v) clamped to the image (BORDER_REPLICATE).
double DirectSample(const cv::Mat& img, double u, double v) {
  u = std::clamp(u, 0.0, img.cols - 1.0);
  v = std::clamp(v, 0.0, img.rows - 1.0);
  const int x0 = static_cast<int>(std::floor(u)), y0 = static_cast<int>(std::floor(v));
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const double ax = u - x0, ay = v - y0;
  auto at = [&](int y, int x) { return static_cast<double>(img.at<float>(y, x)); };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x1)) +
         ay * ((1 - ax) * at(y1, x0) + ax * at(y1, x1));
}

// Perspective maps near a similarity, some reaching past the source's borders.
std::vector<std::array<double, 9>> TestHomographies(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> s(-1.0, 1.0);
  std::vector<std::array<double, 9>> out;
  for (int i = 0; i < n; ++i) {
    const double a = 0.3 * s(rng), sc = 1.0 + 0.3 * s(rng);
    out.push_back({sc * std::cos(a), -sc * std::sin(a), 6.0 * s(rng),  //
                   sc * std::sin(a), sc * std::cos(a), 6.0 * s(rng),   //
                   2e-3 * s(rng), 2e-3 * s(rng), 1.0 + 0.05 * s(rng)});
  }
  return out;
}

void Project(const std::array<double, 9>& m, double x, double y, double* u, double* v) {
  const double w = m[6] * x + m[7] * y + m[8];
  *u = (m[0] * x + m[1] * y + m[2]) / w;
  *v = (m[3] * x + m[4] * y + m[5]) / w;
}

TEST(HomographyWarp, MatchesDirectFormula) {
  const cv::Mat src = RandomImage(23, 37, 1);
  for (const auto& m : TestHomographies(2, 20)) {
    cv::Mat dst;
    WarpBilinear(src, m.data(), 29, 41, &dst);  // 41: five vectors of 8 and a scalar tail
    ASSERT_EQ(dst.rows, 29);
    ASSERT_EQ(dst.cols, 41);
    for (int y = 0; y < dst.rows; ++y)
      for (int x = 0; x < dst.cols; ++x) {
        double u, v;
        Project(m, x, y, &u, &v);
        // Float sample points: about 1e-5 px, so about 1e-5 in value for a
        // gradient ≤ 1; 1e-4 leaves room, far below a wrong tap or weight (≈ 0.1).
        ASSERT_NEAR(dst.at<float>(y, x), DirectSample(src, u, v), 1e-4) << x << "," << y;
      }
  }
}

TEST(HomographyWarp, ReproducesALinearRamp) {
  cv::Mat src(30, 50, CV_32F);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) src.at<float>(y, x) = 0.02f * x - 0.01f * y + 0.5f;
  // A map that stays inside the source: bilinear interpolation of a plane is the plane.
  const std::array<double, 9> m = {0.8, 0.1, 4.0, -0.05, 0.9, 3.0, 1e-3, 5e-4, 1.0};
  cv::Mat dst;
  WarpBilinear(src, m.data(), 20, 35, &dst);
  for (int y = 0; y < dst.rows; ++y)
    for (int x = 0; x < dst.cols; ++x) {
      double u, v;
      Project(m, x, y, &u, &v);
      ASSERT_GT(u, 0.0);
      ASSERT_LT(u, src.cols - 1.0);
      ASSERT_GT(v, 0.0);
      ASSERT_LT(v, src.rows - 1.0);
      EXPECT_NEAR(dst.at<float>(y, x), 0.02 * u - 0.01 * v + 0.5, 2e-6) << x << "," << y;
    }
}

TEST(HomographyWarp, IntegerShiftCopiesAndReplicatesTheBorder) {
  const cv::Mat src = RandomImage(12, 19, 3);
  const std::array<double, 9> m = {1, 0, -4, 0, 1, 3, 0, 0, 1};  // (x - 4, y + 3)
  cv::Mat dst;
  WarpBilinear(src, m.data(), 12, 19, &dst);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 19; ++x) {
      const int sx = std::clamp(x - 4, 0, 18), sy = std::clamp(y + 3, 0, 11);
      EXPECT_EQ(dst.at<float>(y, x), src.at<float>(sy, sx)) << x << "," << y;
    }
}

TEST(HomographyWarp, OneRowAndOneColumnSources) {
  const cv::Mat row = RandomImage(1, 9, 4), col = RandomImage(9, 1, 5);
  const std::array<double, 9> m = {0.7, 0.2, 0.3, 0.1, 0.6, -0.4, 0, 0, 1};
  for (const cv::Mat* src : {&row, &col}) {
    cv::Mat dst;
    WarpBilinear(*src, m.data(), 5, 13, &dst);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 13; ++x) {
        double u, v;
        Project(m, x, y, &u, &v);
        EXPECT_NEAR(dst.at<float>(y, x), DirectSample(*src, u, v), 1e-5);
      }
  }
}

TEST(HomographyWarp, Avx2PathIsBitIdenticalToScalar) {
  if (!WarpAvx2Available()) GTEST_SKIP() << "this CPU has no AVX2; only the scalar path runs here";
  const cv::Mat src = RandomImage(60, 77, 6);
  auto hs = TestHomographies(7, 40);
  // Degenerate maps too: the horizon inside the image (w ≤ 0), w = 0 exactly, huge scales.
  hs.push_back({1, 0, 0, 0, 1, 0, 0.05, 0, -1});
  hs.push_back({1, 0, 0, 0, 1, 0, 0, 0, 0});
  hs.push_back({1e7, 0, 0, 0, -1e7, 0, 0, 1e-3, 1});
  for (const auto& m : hs) {
    cv::Mat a, b;
    WarpBilinear(src, m.data(), 45, 70, &a, WarpPath::kScalar);
    WarpBilinear(src, m.data(), 45, 70, &b, WarpPath::kAvx2);
    ASSERT_EQ(std::memcmp(a.data, b.data, a.total() * sizeof(float)), 0);
  }
  // One-row and two-column sources (the smallest the vector path takes).
  for (const cv::Size size : {cv::Size(50, 1), cv::Size(2, 40)}) {
    const cv::Mat thin = RandomImage(size.height, size.width, 10);
    for (const auto& m : hs) {
      cv::Mat a, b;
      WarpBilinear(thin, m.data(), 9, 21, &a, WarpPath::kScalar);
      WarpBilinear(thin, m.data(), 9, 21, &b, WarpPath::kAvx2);
      ASSERT_EQ(std::memcmp(a.data, b.data, a.total() * sizeof(float)), 0) << size;
    }
  }
  // A source that is a view into a larger image (row stride ≠ width).
  const cv::Mat big = RandomImage(80, 100, 8), view = big(cv::Rect(10, 5, 61, 50));
  cv::Mat a, b;
  WarpBilinear(view, hs[0].data(), 33, 57, &a, WarpPath::kScalar);
  WarpBilinear(view, hs[0].data(), 33, 57, &b, WarpPath::kAvx2);
  ASSERT_EQ(std::memcmp(a.data, b.data, a.total() * sizeof(float)), 0);
  double u, v;
  Project(hs[0], 20, 10, &u, &v);
  EXPECT_NEAR(a.at<float>(10, 20), DirectSample(view.clone(), u, v), 1e-4);
}

// The last float of the source ends right before a page that cannot be
// read: a tap or pair load one float past the image would crash the test
// (ASan does not see gathers).
TEST(HomographyWarp, NoLoadReachesPastTheSource) {
  const long page = ::sysconf(_SC_PAGESIZE);
  ASSERT_GT(page, 0);
  void* mem = ::mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(mem, MAP_FAILED);
  ASSERT_EQ(::mprotect(static_cast<char*>(mem) + page, page, PROT_NONE), 0);
  for (const cv::Size size : {cv::Size(37, 23), cv::Size(2, 30), cv::Size(40, 1), cv::Size(8, 8)}) {
    const size_t floats = static_cast<size_t>(size.area());
    ASSERT_LE(floats * sizeof(float), static_cast<size_t>(page));
    float* data = reinterpret_cast<float*>(static_cast<char*>(mem) + page) - floats;
    cv::Mat src(size, CV_32F, data);
    RandomImage(size.height, size.width, 9).copyTo(src);
    // Maps that sample the last row and column and beyond them; the bottom
    // right output pixel lands past the corner, so it is the corner's value.
    const std::vector<std::array<double, 9>> maps = {
        {1, 0, size.width - 1.0, 0, 1, size.height - 1.0, 0, 0, 1},
        {3, 0, 0, 0, 3, 0, 0, 0, 1},
        {1, 0, size.width - 28.5, 0, 1, size.height - 18.5, 0, 0, 1}};
    for (const auto& m : maps)
      for (const WarpPath path : {WarpPath::kScalar, WarpPath::kAuto}) {
        cv::Mat dst;
        WarpBilinear(src, m.data(), 19, 29, &dst, path);
        EXPECT_EQ(dst.at<float>(18, 28), src.at<float>(size.height - 1, size.width - 1)) << size;
      }
  }
  ::munmap(mem, 2 * page);
}

TEST(HomographyWarp, RejectsBadSources) {
  const std::array<double, 9> m = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  cv::Mat dst;
  EXPECT_THROW(WarpBilinear(cv::Mat(4, 4, CV_8U, cv::Scalar(0)), m.data(), 4, 4, &dst), ValueError);
  EXPECT_THROW(WarpBilinear(cv::Mat(), m.data(), 4, 4, &dst), ValueError);
  EXPECT_THROW(WarpBilinear(cv::Mat(4, 4, CV_32F, cv::Scalar(0)), m.data(), -1, 4, &dst),
               ValueError);
}

}  // namespace
}  // namespace semrec::stereo_detail
