// ZNCC: 1 for a patch with itself and with an affine brightness change,
// near 0 for unrelated patches; the box-filter map equals the direct formula,
// at the reflected borders too.
#include "mvs/stereo/zncc.h"

#include <random>

#include <gtest/gtest.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

FloatImage RandomImage(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  FloatImage img(w, h, {"Y"});
  for (float& v : img.data) v = u(rng);
  return img;
}

// Reflect-101 (OpenCV's default border, the rule ZnccMap documents): -1 -> 1, n -> n - 2.
int Reflect101(int i, int n) { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

// The (2r+1)² window around (cx, cy), borders reflected.
std::vector<float> Patch(const FloatImage& img, int cx, int cy, int r) {
  std::vector<float> p;
  for (int y = cy - r; y <= cy + r; ++y)
    for (int x = cx - r; x <= cx + r; ++x)
      p.push_back(img.at(Reflect101(x, img.width), Reflect101(y, img.height)));
  return p;
}

TEST(Zncc, PatchWithItselfAndAffineChangeIsOne) {
  const FloatImage a = RandomImage(9, 9, 1);
  std::vector<float> p = a.data, q;
  for (float v : p) q.push_back(0.4f * v + 0.25f);
  EXPECT_NEAR(PatchZncc(p, p), 1.0, 1e-9);
  EXPECT_NEAR(PatchZncc(p, q), 1.0, 1e-6);
  std::vector<float> neg;
  for (float v : p) neg.push_back(1.0f - v);
  EXPECT_NEAR(PatchZncc(p, neg), -1.0, 1e-6);
  EXPECT_EQ(PatchZncc(p, std::vector<float>(p.size(), 0.5f)), 0.0);  // constant patch
  EXPECT_THROW(PatchZncc(p, {1.0f}), ValueError);
}

TEST(Zncc, MapIsOneForSelfAndAffineAndLowForUnrelated) {
  const FloatImage a = RandomImage(64, 48, 2), other = RandomImage(64, 48, 3);
  FloatImage affine = a;
  for (float& v : affine.data) v = 1.7f * v + 0.1f;
  const FloatImage self = ZnccMap(a, a, 7), aff = ZnccMap(a, affine, 7), unrel = ZnccMap(a, other, 7);
  double mean_abs_unrelated = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    EXPECT_NEAR(self.data[i], 1.0f, 1e-4f);
    EXPECT_NEAR(aff.data[i], 1.0f, 1e-4f);
    mean_abs_unrelated += std::abs(unrel.data[i]);
  }
  mean_abs_unrelated /= static_cast<double>(a.data.size());
  EXPECT_LT(mean_abs_unrelated, 0.2);  // 49 independent samples: |r| ~ 0.11 on average
}

TEST(Zncc, MapMatchesDirectFormulaInTheInterior) {
  const FloatImage a = RandomImage(40, 30, 4);
  FloatImage b = RandomImage(40, 30, 5);
  for (size_t i = 0; i < b.data.size(); ++i) b.data[i] = 0.6f * a.data[i] + 0.4f * b.data[i];
  for (int window : {3, 7, 11}) {
    const FloatImage z = ZnccMap(a, b, window);
    const int r = window / 2;
    for (int y = r; y < a.height - r; y += 3)
      for (int x = r; x < a.width - r; x += 3)
        EXPECT_NEAR(z.at(x, y), PatchZncc(Patch(a, x, y, r), Patch(b, x, y, r)), 2e-4)
            << "window " << window << " at " << x << "," << y;
  }
}

// Every pixel, the borders included: windows that cross one or two edges
// (an image only a little wider than the window) read reflected pixels.
TEST(Zncc, MapMatchesDirectFormulaAtTheBorders) {
  for (const auto& [w, h] : {std::pair{9, 8}, std::pair{33, 12}}) {
    const FloatImage a = RandomImage(w, h, 6);
    FloatImage b = RandomImage(w, h, 7);
    for (size_t i = 0; i < b.data.size(); ++i) b.data[i] = 0.5f * a.data[i] + 0.5f * b.data[i];
    for (int window : {3, 7}) {
      const FloatImage z = ZnccMap(a, b, window);
      const int r = window / 2;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          EXPECT_NEAR(z.at(x, y), PatchZncc(Patch(a, x, y, r), Patch(b, x, y, r)), 2e-4)
              << w << "x" << h << " window " << window << " at " << x << "," << y;
    }
  }
}

TEST(Zncc, RejectsBadSizes) {
  const FloatImage a = RandomImage(20, 20, 1), b = RandomImage(21, 20, 1);
  EXPECT_THROW(ZnccMap(a, b, 5), ValueError);
  EXPECT_THROW(ZnccMap(a, a, 4), ValueError);
  EXPECT_THROW(ZnccMap(a, a, 25), ValueError);
}

}  // namespace
}  // namespace semrec
