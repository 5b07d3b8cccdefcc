// Depth fill inside class segments, against the closed-form depth of the
// plane the measured pixels lie on.
#include "mvs/stereo/depth_fill.h"

#include <atomic>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "engine/core/errors.h"
#include "engine/dataset/semrec_dataset.h"
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

constexpr std::uint16_t kGround = 1, kBuilding = 2, kVegetation = 3;

// Depth at pixel (x, y) of the plane n·X = c seen by a pinhole camera
// f = 100, principal point (32, 24): z = c / (n · K⁻¹ (x, y, 1)).
double PlaneDepth(int x, int y, const Eigen::Vector3d& n, double c) {
  const Eigen::Vector3d ray((x - 32.0) / 100.0, (y - 24.0) / 100.0, 1.0);
  return c / n.dot(ray);
}

// A 64×48 view of one slanted plane, every pixel labelled `label`.
void SlantedPlane(std::uint16_t label, FloatImage* depth, LabelImage* labels) {
  *depth = FloatImage(64, 48, {"Z"});
  *labels = LabelImage(64, 48, label);
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) depth->at(x, y) = static_cast<float>(PlaneDepth(x, y, n, 8.0));
}

TEST(DepthFill, HolesOnASlantedPlaneGetThePlanesDepth) {
  FloatImage truth, depth;
  LabelImage labels;
  SlantedPlane(kBuilding, &truth, &labels);
  depth = truth;
  FloatImage conf(64, 48, {"confidence"}, 0.0f);
  for (size_t p = 0; p < depth.data.size(); ++p) conf.data[p] = depth.data[p] > 0 ? 0.8f : 0.0f;
  // A 20×14 hole, and every third pixel missing elsewhere.
  int holes = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      if ((x >= 22 && x < 42 && y >= 17 && y < 31) || (x + y) % 3 == 0) {
        depth.at(x, y) = 0.0f;
        conf.at(x, y) = 0.0f;
        ++holes;
      }
  const FloatImage measured = depth;
  const DepthFillStats s = FillDepthInSegments(labels, DepthFillOptions{}, &depth, &conf);
  EXPECT_EQ(s.holes, holes);
  EXPECT_EQ(s.filled, holes);
  EXPECT_EQ(s.measured, 64 * 48 - holes);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      if (measured.at(x, y) > 0) {
        EXPECT_EQ(depth.at(x, y), measured.at(x, y));  // measured depths are kept bit for bit
        EXPECT_EQ(conf.at(x, y), 0.8f);
      } else {
        EXPECT_NEAR(depth.at(x, y), truth.at(x, y), 1e-4 * truth.at(x, y)) << x << "," << y;
        EXPECT_NEAR(conf.at(x, y), 0.5f * 0.8f, 1e-6);  // confidence_scale × the support's mean
      }
    }
}

TEST(DepthFill, SkyIgnoredAndFreePixelsStayHoles) {
  FloatImage truth, depth;
  LabelImage labels;
  SlantedPlane(kGround, &truth, &labels);
  depth = truth;
  for (int x = 20; x < 30; ++x) {
    depth.at(x, 10) = 0.0f, labels.at(x, 10) = 0;         // sky / free
    depth.at(x, 20) = 0.0f, labels.at(x, 20) = kNoLabel;  // an ignored class
    depth.at(x, 30) = 0.0f;                               // ground: filled
  }
  FloatImage no_conf;
  const DepthFillStats s = FillDepthInSegments(labels, DepthFillOptions{}, &depth, &no_conf);
  EXPECT_EQ(s.holes, 10);
  EXPECT_EQ(s.filled, 10);
  for (int x = 20; x < 30; ++x) {
    EXPECT_EQ(depth.at(x, 10), 0.0f);
    EXPECT_EQ(depth.at(x, 20), 0.0f);
    EXPECT_GT(depth.at(x, 30), 0.0f);
  }
  EXPECT_TRUE(no_conf.empty());
}

TEST(DepthFill, AHoleTakesTheDepthOfItsOwnClassNotOfItsNeighbours) {
  // A building wall at z = 5 with a 10 px wide tree trunk at z = 12 in front
  // of it (x in [30, 40)); holes inside the trunk and in the wall beside it.
  // Around the trunk's holes most measured pixels are wall: only the class
  // keeps them out of the trunk's fit.
  FloatImage depth(64, 48, {"Z"});
  LabelImage labels(64, 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool trunk = x >= 30 && x < 40;
      labels.at(x, y) = trunk ? kVegetation : kBuilding;
      const bool hole = (x >= 33 && x < 37) || (x >= 26 && x < 30);
      depth.at(x, y) = hole ? 0.0f : (trunk ? 12.0f : 5.0f);
    }
  FloatImage conf;
  const DepthFillStats s = FillDepthInSegments(labels, DepthFillOptions{}, &depth, &conf);
  EXPECT_EQ(s.filled, 8 * 48);
  for (int y = 0; y < 48; ++y)
    for (int x = 26; x < 37; ++x) {
      if (x >= 30 && x < 33) continue;  // measured trunk pixels
      EXPECT_FLOAT_EQ(depth.at(x, y), x < 30 ? 5.0f : 12.0f) << x << "," << y;
    }
}

TEST(DepthFill, OutliersInTheSupportDoNotMoveTheFill) {
  FloatImage truth, depth;
  LabelImage labels;
  SlantedPlane(kBuilding, &truth, &labels);
  depth = truth;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> far(20.0f, 40.0f);
  std::bernoulli_distribution outlier(0.2);
  for (float& z : depth.data)
    if (outlier(rng)) z = far(rng);  // a fifth of the measured depths are wrong
  for (int y = 18; y < 30; ++y)
    for (int x = 26; x < 38; ++x) depth.at(x, y) = 0.0f;
  FloatImage conf;
  FillDepthInSegments(labels, DepthFillOptions{}, &depth, &conf);
  for (int y = 18; y < 30; ++y)
    for (int x = 26; x < 38; ++x) EXPECT_NEAR(depth.at(x, y), truth.at(x, y), 1e-3 * truth.at(x, y));
}

TEST(DepthFill, SupportOnNoPlaneAndHolesOutOfReachStayEmpty) {
  // Random depths: no plane holds 60% of them within 3%.
  FloatImage depth(64, 48, {"Z"});
  LabelImage labels(64, 48, kVegetation);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> z(5.0f, 15.0f);
  for (float& d : depth.data) d = z(rng);
  for (int y = 20; y < 28; ++y)
    for (int x = 28; x < 36; ++x) depth.at(x, y) = 0.0f;
  FloatImage conf;
  EXPECT_EQ(FillDepthInSegments(labels, DepthFillOptions{}, &depth, &conf).filled, 0);

  // One pass with a support radius of 2 px: only holes within reach of a measured pixel are filled.
  FloatImage wide(64, 48, {"Z"}, 6.0f);
  LabelImage same(64, 48, kGround);
  for (int y = 0; y < 48; ++y)
    for (int x = 16; x < 64; ++x) wide.at(x, y) = 0.0f;  // right three quarters empty
  DepthFillOptions one;
  one.passes = 1;
  one.radius_px = 2;
  one.min_support = 3;
  FillDepthInSegments(same, one, &wide, &conf);
  EXPECT_EQ(wide.at(17, 20), 6.0f);  // tile 16..23 reaches x = 14, 15
  EXPECT_EQ(wide.at(40, 20), 0.0f);
}

TEST(DepthFill, SameResultForAnyThreadCount) {
  FloatImage truth, depth;
  LabelImage labels;
  SlantedPlane(kBuilding, &truth, &labels);
  std::mt19937 rng(11);
  std::bernoulli_distribution drop(0.6);
  for (float& z : truth.data)
    if (drop(rng)) z = 0.0f;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x)
      if ((x / 7 + y / 5) % 4 == 0) labels.at(x, y) = kVegetation;
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    FloatImage d = truth, c(64, 48, {"confidence"}, 0.7f);
    FillDepthInSegments(labels, DepthFillOptions{}, &d, &c);
    return std::make_pair(d.data, c.data);
  };
  EXPECT_EQ(run(1), run(2));
  EXPECT_EQ(run(1), run(4));
}

TEST(DepthFill, BestLabelsSumsTheChannelsOfEachLabel) {
  const LabelSet urban = LabelSet::DefaultUrban();
  FloatImage scores(3, 1, {"sky", "building", "ground", "vegetation"});
  const float px[3][4] = {{0.5f, 0.3f, 0.1f, 0.1f}, {0.1f, 0.6f, 0.2f, 0.1f}, {0.0f, 0.1f, 0.2f, 0.7f}};
  for (int x = 0; x < 3; ++x)
    for (int c = 0; c < 4; ++c) scores.at(x, 0, c) = px[x][c];
  const LabelImage best = BestLabels(scores, urban, "s.exr");
  EXPECT_EQ(best.at(0, 0), 0);  // sky → free
  EXPECT_EQ(best.at(1, 0), urban.Find("building"));
  EXPECT_EQ(best.at(2, 0), urban.Find("vegetation"));

  FloatImage unknown(1, 1, {"sky", "spaceship"});
  try {
    BestLabels(unknown, urban, "s.exr");
    FAIL() << "an unmapped channel was accepted";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("spaceship"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s.exr"), std::string::npos) << e.what();
  }
}

TEST(DepthFill, SizesThatDifferAreRejected) {
  FloatImage depth(10, 10, {"Z"}), conf;
  LabelImage labels(10, 9, kGround);
  EXPECT_THROW(FillDepthInSegments(labels, DepthFillOptions{}, &depth, &conf), ValueError);
  DepthFillOptions bad;
  bad.min_support = 2;
  std::string why;
  EXPECT_FALSE(bad.Check(&why));
  EXPECT_NE(why.find("min_support = 2"), std::string::npos) << why;
  DepthFillOptions huge;
  huge.tile_px = 1 << 28;  // would overflow once doubled over the passes
  EXPECT_FALSE(huge.Check(&why));
  EXPECT_NE(why.find("tile_px = 268435456"), std::string::npos) << why;
  EXPECT_THROW(FillDepthInSegments(LabelImage(10, 10, kGround), huge, &depth, &conf), ValueError);
}

TEST(DepthFill, DatasetDriverWritesFilledMapsAndKeepsTheInputs) {
  testing::ScratchDir dir;
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kPinhole, 64, 48, {100, 100, 32, 24});
  View v;
  v.image_id = 1;
  v.camera_id = 1;
  v.name = "a.png";
  FloatImage truth, depth;
  LabelImage labels;
  SlantedPlane(kBuilding, &truth, &labels);
  depth = truth;
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) depth.at(x, y) = 0.0f;
  v.depth_path = dir / "in/depth/a.exr";
  v.scores_path = dir / "in/scores/a.exr";
  WriteDepthMap(v.depth_path, depth);
  FloatImage scores(64, 48, {"sky", "building"});
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) scores.at(x, y, 1) = 1.0f;
  WriteScoreMap(v.scores_path, scores);
  d.views.push_back(v);
  View no_scores = v;
  no_scores.name = "b.png";
  no_scores.scores_path.clear();
  d.views.push_back(no_scores);

  const DepthFillStats s = FillDepthMaps(d, dir / "out", DepthFillOptions{}, nullptr);
  EXPECT_EQ(s.filled, 100);
  const FloatImage filled = ReadDepthMap(SemrecMapPath(dir / "out", MapKind::kDepth, "a.png"));
  const FloatImage conf = ReadConfidenceMap(SemrecMapPath(dir / "out", MapKind::kConfidence, "a.png"));
  EXPECT_NEAR(filled.at(15, 15), truth.at(15, 15), 1e-3);
  EXPECT_EQ(conf.at(15, 15), 0.5f);  // no confidence map: measured pixels count 1
  EXPECT_EQ(conf.at(30, 30), 1.0f);
  EXPECT_EQ(ReadDepthMap(v.depth_path).at(15, 15), 0.0f);  // the stereo map is untouched
  EXPECT_FALSE(std::filesystem::exists(SemrecMapPath(dir / "out", MapKind::kDepth, "b.png")));

  // Cancelled before any view begins: nothing written, and the error says so.
  const std::atomic<bool> cancel{true};
  try {
    FillDepthMaps(d, dir / "cancelled", DepthFillOptions{}, nullptr, &cancel);
    FAIL() << "a cancelled fill returned";
  } catch (const CancelledError& e) {
    EXPECT_NE(std::string(e.what()).find("0 of 2 views filled"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(SemrecMapPath(dir / "cancelled", MapKind::kDepth, "a.png")));

  // A cancel fails the fill only when it kept a view from being filled: with
  // nothing to fill (the view without scores alone), every view is finished,
  // and the fill returns even though the flag is set.
  Dataset nothing_to_fill = d;
  nothing_to_fill.views = {no_scores};
  const DepthFillStats none = FillDepthMaps(nothing_to_fill, dir / "nothing", DepthFillOptions{}, nullptr, &cancel);
  EXPECT_EQ(none.filled, 0);
  EXPECT_FALSE(std::filesystem::exists(SemrecMapPath(dir / "nothing", MapKind::kDepth, "b.png")));

  // A score map of another size names both files.
  WriteScoreMap(v.scores_path, FloatImage(32, 24, {"sky", "building"}));
  try {
    FillDepthMaps(d, dir / "out", DepthFillOptions{}, nullptr);
    FAIL() << "a score map of another size was accepted";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("32x24"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(v.depth_path.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semrec
