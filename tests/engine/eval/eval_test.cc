#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/eval/eval.h"
#include "engine/eval/nearest_neighbors.h"
#include "engine/eval/sample_io.h"
#include "engine/synth/random.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

GridSpec Spec() {
  GridSpec s;
  s.voxel_size_m = 0.5;
  s.origin_m = Eigen::Vector3d(0.25, 0.25, 0.25);
  s.dims = Eigen::Vector3i(20, 16, 20);
  return s;
}

// Ground slab (z < top) over the whole grid plus a building box on it.
LabeledVolume Scene(int top, int shift_z = 0, int building_label = 2) {
  const GridSpec s = Spec();
  std::vector<std::int32_t> l(static_cast<size_t>(s.num_voxels()), 0);
  for (int z = 0; z < s.dims.z(); ++z)
    for (int y = 0; y < s.dims.y(); ++y)
      for (int x = 0; x < s.dims.x(); ++x) {
        const int zz = z - shift_z;
        int v = 0;
        if (zz < top) v = 1;
        else if (building_label > 0 && x >= 5 && x < 12 && y >= 4 && y < 10 && zz < top + 6) v = building_label;
        l[static_cast<size_t>(s.LinearIndex({x, y, z}))] = v;
      }
  return LabeledVolume::FromDense(s, l, LabelSet::DefaultUrban(), {});
}

std::vector<InterfaceSample> SamplesOf(const LabeledVolume& v) {
  return ExtractInterfaceSamples(v.spec(), v.ToDenseLabels());
}

TEST(Eval, SelfEvaluationIsPerfect) {
  const LabeledVolume gt = Scene(6);
  std::vector<InterfaceSample> samples = SamplesOf(gt);
  int hidden = 0;
  for (auto& s : samples)
    if (s.label_lo != 0 && s.label_hi != 0) s.visible = 0, ++hidden;  // ground under the building
  ASSERT_EQ(hidden, 7 * 6);
  const EvalReport r = Evaluate(gt, samples, gt, {});
  EXPECT_EQ(r.f_score, 1.0);
  EXPECT_EQ(r.volume.miou, 1.0);
  ASSERT_TRUE(r.hidden_recall);
  EXPECT_EQ(*r.hidden_recall, 1.0);
  EXPECT_EQ(r.surface.accuracy.p90_m, 0.0);
}

// Ground under the building, hidden: a result that calls the building
// vegetation finds none of it semantically (per pair: ground|building 0) but
// all of it geometrically; one shifted up by 3 voxels (more than tau) finds
// nothing either way.
TEST(Eval, HiddenRecallPerPairAndGeometric) {
  const LabeledVolume gt = Scene(6);
  std::vector<InterfaceSample> samples = SamplesOf(gt);
  for (auto& s : samples)
    if (s.label_lo != 0 && s.label_hi != 0) s.visible = 0;
  const EvalReport same = Evaluate(gt, samples, gt, {});
  ASSERT_EQ(same.hidden.per_pair.size(), 1u);
  EXPECT_EQ(same.hidden.per_pair[0].label_lo, 1);
  EXPECT_EQ(same.hidden.per_pair[0].label_hi, 2);
  EXPECT_EQ(same.hidden.per_pair[0].hidden, 7 * 6);
  EXPECT_EQ(same.hidden.per_pair[0].recall, 1.0);
  EXPECT_EQ(same.hidden.geometric, 1.0);
  const EvalReport relabeled = Evaluate(gt, samples, Scene(6, 0, 3), {});
  EXPECT_EQ(*relabeled.hidden_recall, 0.0);
  EXPECT_EQ(relabeled.hidden.per_pair[0].recall, 0.0);
  EXPECT_EQ(relabeled.hidden.geometric, 1.0);
  const EvalReport shifted = Evaluate(gt, samples, Scene(6, 3), {});
  EXPECT_EQ(shifted.hidden.geometric, 0.0);
  EXPECT_EQ(relabeled.ToJson()["hidden_recall_per_pair"]["ground|building"]["recall"].get<double>(), 0.0);
}

TEST(Eval, ShiftedSlabGivesTheShiftAsAccuracy) {
  const double v = Spec().voxel_size_m;
  for (int k : {1, 3}) {
    const LabeledVolume gt = Scene(6, 0, 0), shifted = Scene(6, k, 0);
    // A slab over the whole grid: every face sample moves by exactly k voxels.
    const EvalReport r = Evaluate(gt, SamplesOf(gt), shifted, {});
    EXPECT_NEAR(r.surface.accuracy.median_m, k * v, 1e-12);
    EXPECT_NEAR(r.surface.accuracy.mean_m, k * v, 1e-12);
    EXPECT_NEAR(r.surface.accuracy.p90_m, k * v, 1e-12);
    EXPECT_NEAR(r.surface.completeness.mean_m, k * v, 1e-12);
    for (size_t i = 0; i < r.surface.tau_m.size(); ++i)
      EXPECT_EQ(r.surface.precision[i], r.surface.tau_m[i] >= k * v - 1e-12 ? 1.0 : 0.0);
    // Volume: k layers of ground turn wrong of (6 + k) in the union.
    ASSERT_TRUE(r.volume.iou[1]);
    EXPECT_NEAR(*r.volume.iou[1], 6.0 / (6.0 + k), 1e-12);
  }
}

TEST(Eval, RelabeledClassDropsExactlyItsIou) {
  const LabeledVolume gt = Scene(6);
  // Building voxels called "vegetation" in the result.
  const LabeledVolume wrong = Scene(6, 0, 3);
  const EvalReport r = Evaluate(gt, SamplesOf(gt), wrong, {});
  EXPECT_EQ(*r.volume.iou[1], 1.0);
  EXPECT_EQ(*r.volume.iou[2], 0.0);
  EXPECT_EQ(*r.volume.iou[3], 0.0);
  EXPECT_FALSE(r.volume.iou[4]);  // clutter in neither
  EXPECT_NEAR(r.volume.miou, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(r.volume.confusion[2][3], 7 * 6 * 6);
  EXPECT_EQ(r.f_score, 1.0);  // geometry is unchanged
}

TEST(Eval, KdTreeMatchesBruteForce) {
  Rng rng(3);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 500; ++i) pts.emplace_back(rng.Uniform(), rng.Uniform(), rng.Uniform());
  const PointIndex index(pts);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d p(rng.Uniform(-1, 2), rng.Uniform(-1, 2), rng.Uniform(-1, 2));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& x : pts) best = std::min(best, (x - p).norm());
    EXPECT_DOUBLE_EQ(index.NearestDistance(p), best);
  }
  EXPECT_TRUE(std::isinf(PointIndex({}).NearestDistance(Eigen::Vector3d::Zero())));
}

TEST(SampleIo, RoundTripAndBadInput) {
  testing::ScratchDir dir;
  std::vector<InterfaceSample> s = SamplesOf(Scene(4));
  s[3].visible = 0;
  WriteSamplesPly(dir / "s.ply", s);
  EXPECT_EQ(ReadSamplesPly(dir / "s.ply"), s);
  const std::string bytes = ReadFileToString(dir / "s.ply");
  testing::WriteBytes(dir / "trunc.ply", bytes.substr(0, bytes.size() - 5));
  testing::WriteBytes(dir / "header.ply", "ply\nformat ascii 1.0\nend_header\n");
  std::string nan = bytes;
  const double q = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(nan.data() + bytes.find("end_header\n") + 11, &q, sizeof(q));
  testing::WriteBytes(dir / "nan.ply", nan);
  for (const char* name : {"trunc.ply", "header.ply", "nan.ply"}) {
    try {
      ReadSamplesPly(dir / name);
      ADD_FAILURE() << name;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ReadSamplesPly(dir / "missing.ply"), IoError);
}

}  // namespace
}  // namespace semrec
