#include "mvs/sfm/exact_matcher.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>

#include <tbb/global_control.h>

#include "engine/core/errors.h"
#include "tests/mvs/sfm/synthetic_features.h"

namespace semrec {
namespace {

// A second implementation: every angle in double, one pair at a time.
FeatureMatches NaiveMatches(const ImageFeatures& a, const ImageFeatures& b, const ExactMatchOptions& o) {
  auto angle = [](const ImageFeatures& f, int i, const ImageFeatures& g, int j) {
    double dot = 0;
    for (int k = 0; k < 128; ++k) dot += double(f.descriptors[i * 128 + k]) * double(g.descriptors[j * 128 + k]);
    return std::acos(std::min(dot / (512.0 * 512.0), 1.0));
  };
  // Nearest neighbour of `i` of `f` in `g`, or -1 when the tests reject it.
  auto nearest = [&](const ImageFeatures& f, int i, const ImageFeatures& g) {
    double best = 10, second = 10;
    int index = -1;
    for (int j = 0; j < g.size(); ++j) {
      const double d = angle(f, i, g, j);
      if (d < best) {
        second = best;
        best = d;
        index = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (index < 0 || best > o.max_distance_rad || !(best < o.max_ratio * second)) return -1;
    return index;
  };
  FeatureMatches out;
  for (int i = 0; i < a.size(); ++i) {
    const int j = nearest(a, i, b);
    if (j < 0) continue;
    if (o.cross_check && nearest(b, j, a) != i) continue;
    out.emplace_back(i, j);
  }
  return out;
}

TEST(ExactMatcher, MatchesEqualASecondImplementationAcrossBlocks) {
  // 700 keypoints in the first image: three blocks of dot products.
  const testing::TwoViews v = testing::MakeTwoViews(500, 200, 7);
  const ExactMatchOptions o;
  const FeatureMatches got = MatchDescriptors(v.a, v.b, o);
  EXPECT_EQ(got, NaiveMatches(v.a, v.b, o));
  // The planted pairs are what it finds.
  int planted = 0;
  for (const auto& [i, j] : got) planted += (i == j && i < v.num_shared);
  EXPECT_GE(planted, 490);
  EXPECT_LE(static_cast<int>(got.size()) - planted, 5);

  ExactMatchOptions one_way = o;
  one_way.cross_check = false;
  EXPECT_EQ(MatchDescriptors(v.a, v.b, one_way), NaiveMatches(v.a, v.b, one_way));
}

TEST(ExactMatcher, RatioTestAndCrossCheckRejectAmbiguousMatches) {
  std::mt19937 rng(3);
  const std::vector<std::uint8_t> d = testing::RandomDescriptor(rng), e = testing::RandomDescriptor(rng);
  ImageFeatures a, b;
  // a0's two nearest in b are equally near: the ratio test drops it.
  testing::AddKeypoint(&a, 0, 0, d);
  testing::AddKeypoint(&b, 0, 0, d);
  testing::AddKeypoint(&b, 1, 1, d);
  const ExactMatchOptions o;
  EXPECT_TRUE(MatchDescriptors(a, b, o).empty());

  // a0 and a1 both have b0 as nearest; b0's nearest is a1 only.
  ImageFeatures c, f;
  std::vector<std::uint8_t> mix(128);  // 0.7 e + 0.3 d: nearer to e than to d, farther than e itself
  for (int k = 0; k < 128; ++k) mix[k] = static_cast<std::uint8_t>(std::lround(0.7 * e[k] + 0.3 * d[k]));
  testing::AddKeypoint(&c, 0, 0, mix);
  testing::AddKeypoint(&c, 1, 0, e);
  testing::AddKeypoint(&f, 0, 0, e);
  testing::AddKeypoint(&f, 5, 5, d);
  ExactMatchOptions loose = o;
  loose.max_ratio = 1.0;  // only the cross check decides
  EXPECT_EQ(MatchDescriptors(c, f, loose), (FeatureMatches{{1, 0}}));
  loose.cross_check = false;
  EXPECT_EQ(MatchDescriptors(c, f, loose), (FeatureMatches{{0, 0}, {1, 0}}));
  EXPECT_TRUE(MatchDescriptors(ImageFeatures{}, f, o).empty());
}

TEST(ExactMatcher, RatioTestCutsAtItsValue) {
  // b1 = a blend of the query q and b2: the angle ratio q-b1 / q-b2 grows
  // with the blend; pick blends just under and just over max_ratio 0.8.
  std::mt19937 rng(21);
  const std::vector<std::uint8_t> q = testing::RandomDescriptor(rng), b2 = testing::RandomDescriptor(rng);
  auto angle = [](const std::vector<std::uint8_t>& x, const std::vector<std::uint8_t>& y) {
    double dot = 0;
    for (int k = 0; k < 128; ++k) dot += double(x[k]) * double(y[k]);
    return std::acos(std::min(dot / (512.0 * 512.0), 1.0));
  };
  auto blend = [&](double w) {
    std::vector<std::uint8_t> b(128);
    for (int k = 0; k < 128; ++k) b[k] = static_cast<std::uint8_t>(std::lround((1 - w) * q[k] + w * b2[k]));
    return b;
  };
  std::vector<std::uint8_t> under, over;
  for (double w = 0.0; w <= 1.0 && (under.empty() || over.empty()); w += 0.001) {
    const std::vector<std::uint8_t> b1 = blend(w);
    const double ratio = angle(q, b1) / angle(q, b2);
    if (under.empty() && ratio > 0.790 && ratio < 0.798) under = b1;
    if (over.empty() && ratio > 0.802 && ratio < 0.810) over = b1;
  }
  ASSERT_FALSE(under.empty());
  ASSERT_FALSE(over.empty());
  ExactMatchOptions o;
  o.max_distance_rad = M_PI / 2;  // only the ratio decides
  auto match = [&](const std::vector<std::uint8_t>& b1) {
    ImageFeatures a, b;
    testing::AddKeypoint(&a, 0, 0, q);
    testing::AddKeypoint(&b, 0, 0, b1);
    testing::AddKeypoint(&b, 1, 1, b2);
    return MatchDescriptors(a, b, o);
  };
  EXPECT_EQ(match(under), (FeatureMatches{{0, 0}}));
  EXPECT_TRUE(match(over).empty());
}

TEST(ExactMatcher, VerificationKeepsTheEpipolarInliers) {
  testing::TwoViews v = testing::MakeTwoViews(200, 0, 11);
  FeatureMatches matches;
  for (int k = 0; k < v.num_shared; ++k) matches.emplace_back(k, k);
  // 60 wrong matches: the second image's keypoints of other points.
  for (int k = 0; k < 60; ++k) matches.emplace_back(k, (k * 37 + 101) % v.num_shared);
  const ExactMatchOptions o;
  const FeatureMatches inliers = VerifyMatches(v.a, v.b, matches, o);
  int right = 0, wrong = 0;
  for (const auto& [i, j] : inliers) (i == j ? right : wrong)++;
  EXPECT_EQ(right, 200);
  // A wrong match survives only where it happens to lie within 4 px of its epipolar line.
  EXPECT_LE(wrong, 4);

  // Fewer than min_inliers: the pair is dropped.
  const FeatureMatches few(matches.begin(), matches.begin() + 14);
  EXPECT_TRUE(VerifyMatches(v.a, v.b, few, o).empty());
}

TEST(ExactMatcher, KeypointsOnTheImageEdgeAreLeftOut) {
  std::mt19937 rng(1);
  ImageFeatures f;
  const std::vector<std::pair<float, float>> xy = {{10, 10}, {0.5f, 50}, {99.5f, 50}, {50, 79.7f}, {50, 2}, {98, 78}};
  for (const auto& [x, y] : xy) testing::AddKeypoint(&f, x, y, testing::RandomDescriptor(rng));
  std::vector<int> kept;
  const ImageFeatures in = InteriorFeatures(f, 100, 80, 2.0, &kept);
  EXPECT_EQ(kept, (std::vector<int>{0, 4, 5}));
  ASSERT_EQ(in.size(), 3);
  EXPECT_EQ(in.xy[2], 50.0f);
  EXPECT_TRUE(std::equal(in.descriptors.begin() + 128, in.descriptors.begin() + 256, f.descriptors.begin() + 4 * 128));
  EXPECT_EQ(InteriorFeatures(f, 0, 0, 2.0, &kept).size(), 6);  // no camera size: all kept
}

TEST(ExactMatcher, PairsFollowColmapsSequentialAndExhaustiveMatchers) {
  // n = 6, overlap 3: the next two images and those 1, 2, 4 ahead.
  const std::vector<std::pair<int, int>> expected = {{0, 1}, {0, 2}, {0, 4}, {1, 2}, {1, 3}, {1, 5},
                                                     {2, 3}, {2, 4}, {3, 4}, {3, 5}, {4, 5}};
  EXPECT_EQ(SequentialPairs(6, 3), expected);
  // COLMAP 3.8's sequential_matcher (overlap 10) made 1055 pairs of the 101
  // CamVid 0016E5 frames (its database, counted with sqlite3).
  EXPECT_EQ(SequentialPairs(101, 10).size(), 1055u);
  EXPECT_EQ(ExhaustivePairs(11).size(), 55u);
  EXPECT_TRUE(ExhaustivePairs(1).empty());
  EXPECT_THROW(SequentialPairs(5, 0), ValueError);
}

TEST(ExactMatcher, SameMatchesForAnyThreadCount) {
  std::vector<ImageFeatures> features;
  for (unsigned s = 0; s < 3; ++s) {
    const testing::TwoViews v = testing::MakeTwoViews(150, 100, 20 + s);
    features.push_back(v.a);
    features.push_back(v.b);
  }
  const auto pairs = ExhaustivePairs(static_cast<int>(features.size()));
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::atomic<int> calls{0};
    auto out = MatchImagePairs(features, pairs, ExactMatchOptions{}, [&] { ++calls; });
    EXPECT_EQ(calls.load(), static_cast<int>(pairs.size()));
    return out;
  };
  const auto one = run(1), four = run(4);
  ASSERT_EQ(one.size(), four.size());
  int matched = 0;
  for (size_t k = 0; k < one.size(); ++k) {
    EXPECT_EQ(one[k].i, pairs[k].first);
    EXPECT_EQ(one[k].j, pairs[k].second);
    EXPECT_EQ(one[k].inliers, four[k].inliers) << "pair " << k;
    matched += !one[k].inliers.empty();
  }
  EXPECT_GE(matched, 3);  // the three planted pairs at least
}

TEST(ExactMatcher, BadPairsOptionsAndCancellationAreReported) {
  const testing::TwoViews v = testing::MakeTwoViews(20, 0, 5);
  const std::vector<ImageFeatures> features = {v.a, v.b};
  EXPECT_THROW(MatchImagePairs(features, {{0, 2}}, ExactMatchOptions{}), ValueError);
  EXPECT_THROW(MatchImagePairs(features, {{1, 1}}, ExactMatchOptions{}), ValueError);
  ExactMatchOptions bad;
  bad.max_ratio = 1.5;
  std::string why;
  EXPECT_FALSE(bad.Check(&why));
  EXPECT_NE(why.find("max_ratio = 1.5"), std::string::npos) << why;
  EXPECT_THROW(MatchImagePairs(features, {{0, 1}}, bad), ValueError);
  bad = ExactMatchOptions{};
  bad.min_inliers = 14;
  EXPECT_FALSE(bad.Check(&why));
  EXPECT_NE(why.find("exact_matcher.min_inliers = 14 must be >= 15"), std::string::npos) << why;
  const std::atomic<bool> cancel{true};
  EXPECT_THROW(MatchImagePairs(features, {{0, 1}}, ExactMatchOptions{}, {}, &cancel), CancelledError);
}

}  // namespace
}  // namespace semrec
