// The data terms on maps handed over in memory (ViewMaps, ViewMapSource)
// against the same maps read from files, and the checks a caller's maps go
// through in place of the map readers'.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dataterms/tsdf.h"
#include "dataterms/unary_volume.h"
#include "dataterms/view_evidence.h"
#include "engine/core/errors.h"
#include "tests/dataterms/plane_scene.h"

namespace semrec {
namespace {

// Three views, each with its own depth, confidence and scores written to
// files, and the same images kept in memory as a caller would hold them.
struct ThreeViews {
  PlaneScene scene{2.0};
  std::vector<std::shared_ptr<const ViewMaps>> maps;

  ThreeViews() {
    AddTurnedView(&scene, 0.2, {0.1, 0.0, 0.2}, 1.7f);
    AddTurnedView(&scene, -0.3, {-0.2, 0.1, 0.4}, 2.3f);
    scene.spec.dims = {20, 16, 40};
    scene.spec.origin_m = {-0.95, -0.75, 0.05};
    const Camera& cam = scene.dataset.cameras.at(1);
    for (size_t k = 0; k < scene.dataset.views.size(); ++k) {
      View& view = scene.dataset.views[k];
      auto m = std::make_shared<ViewMaps>();
      m->depth = ReadDepthMap(view.depth_path);  // the files' depths, as written above
      m->depth.at(3, 4) = 0.0f;
      m->confidence = FloatImage(cam.width, cam.height, {"confidence"}, 0.5f + 0.2f * k);
      m->confidence.at(7, 2) = 0.0f;
      m->scores = FloatImage(cam.width, cam.height, {"sky", "ground", "building", "vegetation", "clutter"});
      for (int y = 0; y < cam.height; ++y)
        for (int x = 0; x < cam.width; ++x) {
          const float sky = x < 3 ? 0.6f : 0.1f;  // a strip where sky wins
          const float rest = (1.0f - sky) / 4;
          const float pv[5] = {sky, rest * (1 + 0.1f * k), rest, rest * (1 - 0.1f * k), rest};
          for (int c = 0; c < 5; ++c) m->scores.at(x, y, c) = pv[c];
        }
      m->depth_source = "memory depth " + std::to_string(k);
      view.depth_path = scene.dir / ("m" + std::to_string(k) + ".depth.exr");
      view.confidence_path = scene.dir / ("m" + std::to_string(k) + ".confidence.exr");
      view.scores_path = scene.dir / ("m" + std::to_string(k) + ".scores.exr");
      WriteDepthMap(view.depth_path, m->depth);
      WriteConfidenceMap(view.confidence_path, m->confidence);
      WriteScoreMap(view.scores_path, m->scores);
      maps.push_back(std::move(m));
    }
  }
  ViewMapSource Source() const {
    return [this](int vi) { return maps.at(static_cast<size_t>(vi)); };
  }
};

TEST(ViewMaps, MemoryGivesTheCostsOfTheFiles) {
  // Each view's maps differ (depth, confidence, scores), so a source that
  // hands a view another view's maps, or drops one, changes the sums.
  ThreeViews t;
  for (const DataTermKind kind : {DataTermKind::kSemantic, DataTermKind::kTvFlux}) {
    DataTermOptions options;
    options.kind = kind;
    const UnaryVolume files = AccumulateUnaries(t.scene.dataset, t.scene.spec, options);
    const UnaryVolume memory = AccumulateUnaries(t.scene.dataset, t.scene.spec, options, {}, t.Source());
    EXPECT_EQ(files.costs, memory.costs);
    EXPECT_EQ(files.observed, memory.observed);
    EXPECT_EQ(files.stats.valid_depth, memory.stats.valid_depth);
    EXPECT_EQ(files.stats.sky, memory.stats.sky);
  }
  DataTermOptions tsdf;
  tsdf.kind = DataTermKind::kTsdf;
  const TsdfVolume files = IntegrateTsdf(t.scene.dataset, t.scene.spec, tsdf);
  const TsdfVolume memory = IntegrateTsdf(t.scene.dataset, t.scene.spec, tsdf, {}, t.Source());
  EXPECT_EQ(files.tsdf, memory.tsdf);
  EXPECT_EQ(files.weight, memory.weight);

  // And the sums do depend on which maps a view gets.
  const ViewMapSource swapped = [&t](int vi) { return t.maps.at(static_cast<size_t>(2 - vi)); };
  DataTermOptions semantic;
  EXPECT_NE(AccumulateUnaries(t.scene.dataset, t.scene.spec, semantic, {}, swapped).costs,
            AccumulateUnaries(t.scene.dataset, t.scene.spec, semantic, {}, t.Source()).costs);
}

TEST(ViewMaps, MovedMapsGiveTheSameEvidence) {
  ThreeViews t;
  const View& view = t.scene.dataset.views[2];
  const ViewEvidence copied = MakeViewEvidence(t.scene.dataset, view, *t.maps[2], DataTermOptions{});
  ViewMaps owned = *t.maps[2];
  const ViewEvidence moved = MakeViewEvidence(t.scene.dataset, view, std::move(owned), DataTermOptions{});
  EXPECT_TRUE(owned.depth.data.empty());       // moved out, not copied
  EXPECT_TRUE(owned.confidence.data.empty());
  EXPECT_FALSE(owned.scores.data.empty());     // the scores are only read
  EXPECT_EQ(copied.depth, moved.depth);
  EXPECT_EQ(copied.weight, moved.weight);
  EXPECT_EQ(copied.class_cost, moved.class_cost);
  EXPECT_EQ(copied.sky_cost, moved.sky_cost);
}

TEST(ViewMaps, EvidenceCountsWhatTheMapsHold) {
  ThreeViews t;
  const ViewEvidence ev = MakeViewEvidence(t.scene.dataset, t.scene.dataset.views[1], *t.maps[1], DataTermOptions{});
  const Camera& cam = t.scene.dataset.cameras.at(1);
  EXPECT_EQ(ev.stats.pixels, cam.width * cam.height);
  EXPECT_EQ(ev.stats.missing_depth, 2);  // the turned view's hole and (3, 4)
  EXPECT_EQ(ev.stats.valid_depth, cam.width * cam.height - 2);
  EXPECT_EQ(ev.stats.sky, 3 * cam.height);
  EXPECT_FLOAT_EQ(ev.weight[2 * cam.width + 7], 0.0f);
  EXPECT_FLOAT_EQ(ev.weight[0], 0.7f);
}

// The message of MakeViewEvidence on view 0 with `maps`, or "" when it passes.
std::string FailureOf(const ThreeViews& t, const ViewMaps& maps, DataTermKind kind = DataTermKind::kSemantic) {
  DataTermOptions options;
  options.kind = kind;
  try {
    MakeViewEvidence(t.scene.dataset, t.scene.dataset.views[0], maps, options);
  } catch (const ValueError& e) {
    return e.what();
  }
  return "";
}

TEST(ViewMaps, BadMapsNameTheSourceAndTheValue) {
  ThreeViews t;
  const ViewMaps& good = *t.maps[0];
  ASSERT_EQ(FailureOf(t, good), "");
  auto expect_has = [](const std::string& what, const std::vector<std::string>& parts) {
    ASSERT_FALSE(what.empty());
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << what << " lacks " << p;
  };
  {
    ViewMaps m = good;
    m.depth = FloatImage(15, 12, {"Z"}, 1.0f);
    expect_has(FailureOf(t, m), {"memory depth 0", "15x12", "16x12"});
  }
  for (const float bad : {-1.0f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    ViewMaps m = good;
    m.depth.at(5, 3) = bad;
    expect_has(FailureOf(t, m), {"memory depth 0", "depth at pixel (5, 3)"});
  }
  {
    ViewMaps m = good;
    m.confidence.at(2, 9) = -0.5f;
    m.confidence_source.clear();  // unnamed: the view's name stands in
    expect_has(FailureOf(t, m), {"view 'v.png' confidence map", "pixel (2, 9)", "-0.5"});
  }
  {
    ViewMaps m = good;
    m.depth = FloatImage(16, 12, {"Z", "W"}, 1.0f);
    expect_has(FailureOf(t, m), {"memory depth 0", "has 1 channel(s), not 2"});
  }
  {
    ViewMaps m = good;
    m.scores = FloatImage();
    expect_has(FailureOf(t, m), {"view 'v.png'", "no class score map"});
    EXPECT_EQ(FailureOf(t, m, DataTermKind::kTvFlux), "");  // TV-Flux reads no scores
  }
  {
    ViewMaps m = good;
    m.scores.channel_names[2] = "roof";
    m.scores_source = "segmenter output 0";
    expect_has(FailureOf(t, m), {"segmenter output 0", "'roof'"});
  }
  {
    ViewMaps m = good;
    m.scores.at(4, 4, 1) = -0.1f;
    expect_has(FailureOf(t, m), {"view 'v.png' score map", "pixel (4, 4)", "'ground'"});
  }
  // Shapes the readers would never return.
  {
    ViewMaps m = good;
    m.depth.data.resize(10);
    expect_has(FailureOf(t, m), {"memory depth 0", "has 10 values", "needs 192"});
  }
  {
    ViewMaps m = good;
    m.confidence.data.push_back(1.0f);
    expect_has(FailureOf(t, m), {"view 'v.png' confidence map", "has 193 values"});
  }
  {
    ViewMaps m = good;
    m.confidence.data.clear();  // a size but no values is not "no confidence"
    expect_has(FailureOf(t, m), {"confidence map", "has 0 values"});
  }
  {
    ViewMaps m = good;
    m.scores.channel_names.clear();
    expect_has(FailureOf(t, m), {"view 'v.png' score map", "no channels"});
  }
  {
    ViewMaps m = good;
    m.scores.channel_names[3] = "building";
    expect_has(FailureOf(t, m), {"score map", "duplicate channel name 'building'"});
  }
  {
    ViewMaps m = good;
    m.scores.channel_names[3] = "";
    expect_has(FailureOf(t, m), {"score map", "empty channel name"});
  }
  const ViewMapSource none = [](int) { return std::shared_ptr<const ViewMaps>(); };
  try {
    AccumulateUnaries(t.scene.dataset, t.scene.spec, DataTermOptions{}, {}, none);
    FAIL();
  } catch (const ValueError& e) {
    expect_has(e.what(), {"view 'v.png'", "gave no maps"});
  }
}

}  // namespace
}  // namespace semrec
