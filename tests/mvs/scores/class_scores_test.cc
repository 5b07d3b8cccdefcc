// Softmax, resizing and the class -> semrec mapping on tiny hand-made
// images, against values computed by hand (no network needed).
#include "mvs/scores/class_scores.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

// CamVid-like mapping: Sky -> sky, Road/Pavement -> ground, Tree ->
// vegetation, Unlabelled ignored; ids = channel index.
LabelSet Mapping() {
  LabelSet s = LabelSet::DefaultUrban();
  s.MapExternal({"Sky", 0, ExternalTarget::kSky, -1});
  s.MapExternal({"Road", 1, ExternalTarget::kLabel, s.Find("ground")});
  s.MapExternal({"Pavement", 2, ExternalTarget::kLabel, s.Find("ground")});
  s.MapExternal({"Tree", 3, ExternalTarget::kLabel, s.Find("vegetation")});
  s.MapExternal({"Unlabelled", 4, ExternalTarget::kIgnore, -1});
  return s;
}

TEST(ClassScores, SoftmaxMatchesHandValuesAndSurvivesHugeLogits) {
  FloatImage logits(2, 1, {"a", "b", "c"});
  const float l2 = std::log(2.0f), l3 = std::log(3.0f);
  logits.at(0, 0, 0) = 0;
  logits.at(0, 0, 1) = l2;
  logits.at(0, 0, 2) = l3;  // exp: 1 2 3 -> 1/6 2/6 3/6
  logits.at(1, 0, 0) = 1000;
  logits.at(1, 0, 1) = 1000;
  logits.at(1, 0, 2) = 1000 - l2;  // exp ratio 1 1 0.5 -> 0.4 0.4 0.2
  const FloatImage p = Softmax(logits);
  EXPECT_EQ(p.channel_names, logits.channel_names);
  EXPECT_NEAR(p.at(0, 0, 0), 1.0 / 6, 1e-6);
  EXPECT_NEAR(p.at(0, 0, 1), 2.0 / 6, 1e-6);
  EXPECT_NEAR(p.at(0, 0, 2), 3.0 / 6, 1e-6);
  // exp(1000) overflows a float: only differences to the max may be used.
  // (1000 - ln 2 is not exact in float; use the stored value.)
  const double e = std::exp(static_cast<double>(logits.at(1, 0, 2)) - 1000.0);
  EXPECT_NEAR(e, 0.5, 1e-4);
  EXPECT_NEAR(p.at(1, 0, 0), 1 / (2 + e), 1e-6);
  EXPECT_NEAR(p.at(1, 0, 1), 1 / (2 + e), 1e-6);
  EXPECT_NEAR(p.at(1, 0, 2), e / (2 + e), 1e-6);
  logits.at(1, 0, 1) = std::nanf("");
  EXPECT_THROW(Softmax(logits), ValueError);
}

TEST(ClassScores, ResizeIsBilinearUpAndAreaDown) {
  FloatImage two(2, 1, {"a", "b"});
  two.at(0, 0, 0) = 1;
  two.at(1, 0, 1) = 1;
  // Pixel centres aligned: x_src = (x + 0.5) / 2 - 0.5 = -0.25 (clamped), 0.25, 0.75, 1.25.
  const FloatImage up = ResizeScores(two, 4, 1);
  const float a[4] = {1, 0.75f, 0.25f, 0};
  for (int x = 0; x < 4; ++x) {
    EXPECT_NEAR(up.at(x, 0, 0), a[x], 1e-6) << x;
    EXPECT_NEAR(up.at(x, 0, 1), 1 - a[x], 1e-6) << x;
  }
  FloatImage four(4, 2, {"v"});
  const float v[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  for (int i = 0; i < 8; ++i) four.data[i] = v[i];
  const FloatImage down = ResizeScores(four, 2, 1);  // means of 2x2 blocks
  EXPECT_NEAR(down.at(0, 0), (1 + 2 + 5 + 6) / 4.0, 1e-5);
  EXPECT_NEAR(down.at(1, 0), (3 + 4 + 7 + 8) / 4.0, 1e-5);
  EXPECT_EQ(ResizeScores(four, 4, 2).data, four.data);
  EXPECT_THROW(ResizeScores(four, 0, 2), ValueError);
}

TEST(ClassScores, ProbabilitiesNotLogitsAreInterpolated) {
  FloatImage logits(2, 1, {"A", "B", "C"});
  const float l[2][3] = {{10, 0, 5}, {0, 10, 5}};
  for (int x = 0; x < 2; ++x)
    for (int c = 0; c < 3; ++c) logits.at(x, 0, c) = l[x][c];
  auto softmax = [&](int x, int c) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::exp(l[x][k]);
    return std::exp(l[x][c]) / s;
  };
  const FloatImage p = LogitsToProbabilities(logits, 4, 1);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(p.at(1, 0, c), 0.75 * softmax(0, c) + 0.25 * softmax(1, c), 1e-6) << c;
  // The middle stays a mixture of A and B; C (5 at both ends) stays unlikely.
  EXPECT_LT(p.at(1, 0, 2), 0.01);
}

TEST(ClassScores, MapSumsPerLabelDropsIgnoredAndRenormalises) {
  FloatImage probs(2, 1, {"Sky", "Road", "Pavement", "Tree", "Unlabelled"});
  const float p0[5] = {0.1f, 0.2f, 0.3f, 0.2f, 0.2f};
  for (int c = 0; c < 5; ++c) probs.at(0, 0, c) = p0[c];
  probs.at(1, 0, 4) = 1.0f;  // all mass ignored
  const FloatImage s = MapToSemrecScores(probs, Mapping(), "tiny");
  ASSERT_EQ(s.channel_names,
            (std::vector<std::string>{"sky", "ground", "building", "vegetation", "clutter"}));
  EXPECT_NEAR(s.at(0, 0, 0), 0.1 / 0.8, 1e-6);
  EXPECT_NEAR(s.at(0, 0, 1), 0.5 / 0.8, 1e-6);
  EXPECT_NEAR(s.at(0, 0, 2), 0.0, 1e-7);
  EXPECT_NEAR(s.at(0, 0, 3), 0.2 / 0.8, 1e-6);
  EXPECT_NEAR(s.at(0, 0, 4), 0.0, 1e-7);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(s.at(1, 0, c), 0.0f);

  // Channels named like labels (semrec's own maps) pass through; "free" is sky.
  FloatImage own(1, 1, {"free", "clutter"});
  own.at(0, 0, 0) = 1;
  own.at(0, 0, 1) = 3;
  const FloatImage o = MapToSemrecScores(own, LabelSet::DefaultUrban(), "own");
  EXPECT_NEAR(o.at(0, 0, 0), 0.25, 1e-6);
  EXPECT_NEAR(o.at(0, 0, 4), 0.75, 1e-6);

  FloatImage unknown(1, 1, {"Sky", "Lamp"});
  try {
    MapToSemrecScores(unknown, Mapping(), "lamp.exr");
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("lamp.exr"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Lamp"), std::string::npos) << e.what();
  }
  probs.at(0, 0, 2) = -0.5f;
  EXPECT_THROW(MapToSemrecScores(probs, Mapping(), "neg"), ValueError);
}

TEST(ClassScores, LabelImagesBecomeOneHotIshScores) {
  LabelImage labels(3, 1);
  labels.at(0, 0) = 3;  // Tree -> vegetation
  labels.at(1, 0) = 0;  // Sky
  labels.at(2, 0) = 4;  // Unlabelled: no evidence
  const FloatImage s = ScoresFromLabelImage(labels, Mapping(), 0.9, "l.png");
  ASSERT_EQ(s.channels(), 5);
  for (int c = 0; c < 5; ++c) {
    EXPECT_NEAR(s.at(0, 0, c), c == 3 ? 0.9 : 0.025, 1e-7) << c;
    EXPECT_NEAR(s.at(1, 0, c), c == 0 ? 0.9 : 0.025, 1e-7) << c;
    EXPECT_EQ(s.at(2, 0, c), 0.0f);
  }
  // Without an external list the ids are semrec labels (0 = sky).
  const FloatImage own = ScoresFromLabelImage(labels, LabelSet::DefaultUrban(), 1.0, "own.png");
  EXPECT_EQ(own.at(0, 0, 3), 1.0f);  // id 3 = vegetation
  EXPECT_EQ(own.at(2, 0, 4), 1.0f);  // id 4 = clutter
  labels.at(0, 0) = 9;
  try {
    ScoresFromLabelImage(labels, Mapping(), 0.9, "l.png");
    FAIL() << "expected ValueError";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("l.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("id 9"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ScoresFromLabelImage(labels, LabelSet::DefaultUrban(), 0.9, "own.png"),
               ValueError);  // 9 is no semrec label
  EXPECT_THROW(ScoresFromLabelImage(LabelImage(1, 1), Mapping(), 0.1, "c"), ValueError);
}

}  // namespace
}  // namespace semrec
