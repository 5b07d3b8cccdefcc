// Half-precision storage of x^{ij} and p (SolverOptions::half_precision_storage):
// the labels equal those of the single-precision solve on structured scenes
// wherever that solve decides the voxel,
// the energies agree closely, and checkpoints of it round-trip and resume.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include <Imath/half.h>

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "solvers/kernel_context.h"
#include "solvers/solver.h"
#include "solvers/solver_state.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

// Ground, two boxes and a floating ball under noisy data costs (the kind of
// problem reconstruction produces); a 3 × 3 × 3 block domain.
LabelingProblem Scene(int n, unsigned seed) {
  PriorSet priors(n, WulffPrior{{WulffShape::Ball(0.3)}});
  priors.Set(0, 1, WulffPrior{{WulffShape::DirectionFavoring({0, 0, 1}, 0.15, 0.2)}});
  LabelingProblem p(n, priors);
  const int d = 24;
  p.AddBox({0, 0, 0}, {d, d, d});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int z = 0; z < d; ++z)
    for (int y = 0; y < d; ++y)
      for (int x = 0; x < d; ++x) {
        int truth = z < 6 ? 1 : 0;
        if (z >= 6 && z < 14 && x > 3 && x < 11 && y > 3 && y < 9) truth = 2;
        if (z >= 6 && z < 18 && x > 12 && x < 21 && y > 12 && y < 21) truth = 3;
        if ((x - 7) * (x - 7) + (y - 17) * (y - 17) + (z - 17) * (z - 17) < 9) truth = 4;
        truth = std::min(truth, n - 1);
        for (int i = 0; i < n; ++i) p.SetDataCost({x, y, z}, i, u(rng) + (i == truth ? 0.0f : 0.4f));
      }
  return p;
}

SolverOptions Options(bool half) {
  SolverOptions o;
  o.max_iterations = 3000;
  o.half_precision_storage = half;
  return o;
}

TEST(HalfPrecision, ConversionRoundsToNearest) {
  EXPECT_EQ(FloatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(FloatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(HalfToFloat(0x3555), 0.333251953125f);  // nearest binary16 to 1/3
  EXPECT_EQ(HalfToFloat(FloatToHalf(1.0f / 3.0f)), 0.333251953125f);
  EXPECT_EQ(HalfToFloat(FloatToHalf(1.0f + 1.0f / 4096)), 1.0f);  // tie to even
}

// Against a second implementation (Imath, OpenEXR's half): every half value
// converts back and forth bit for bit, and floats across the whole range
// (subnormal, normal, ties, overflow to infinity) round to the same half.
TEST(HalfPrecision, ConversionMatchesImath) {
  for (std::uint32_t h = 0; h <= 0xffff; ++h) {
    const auto bits = static_cast<std::uint16_t>(h);
    if ((bits & 0x7c00) == 0x7c00 && (bits & 0x03ff) != 0) continue;  // NaN payloads
    ASSERT_EQ(HalfToFloat(bits), imath_half_to_float(bits)) << std::hex << h;
    ASSERT_EQ(FloatToHalf(imath_half_to_float(bits)), bits) << std::hex << h;
  }
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> any;
  for (int k = 0; k < 1000000; ++k) {
    std::uint32_t u = any(rng);
    // Half the draws near half's range (|x| < 2^17), where the rounding matters.
    if (k % 2 == 0) u = (u & 0x80000000u) | (0x30000000u + (u & 0x0fffffffu) % 0x18000000u);
    float f;
    std::memcpy(&f, &u, 4);
    if (std::isnan(f)) continue;
    ASSERT_EQ(FloatToHalf(f), imath_float_to_half(f)) << f;
  }
}

TEST(HalfPrecision, SameLabelsAsSinglePrecision) {
  for (unsigned seed : {1u, 2u}) {
    const LabelingProblem p = Scene(5, seed);
    SolverSummary s32, s16;
    const LabelingSolution a = Solve(Options(false), p, &s32);
    const LabelingSolution b = Solve(Options(true), p, &s16);
    EXPECT_EQ(s32.termination, TerminationType::kConverged) << s32.BriefReport();
    EXPECT_EQ(s16.termination, TerminationType::kConverged) << s16.BriefReport();
    // Where the single-precision relaxation decides the voxel (its largest x^i
    // ≥ 0.55) the labels must be equal; voxels with a near tie (a fractional,
    // non-tight optimum such as x = (½, 0, ½, 0, 0)) may flip under any
    // rounding and must be rare.
    int differ = 0, undecided = 0;
    for (size_t k = 0; k < a.labels.size(); ++k) {
      const size_t b0 = k / kBlockVoxels * 5 * kBlockVoxels + k % kBlockVoxels;
      const float top = a.soft[b0 + a.labels[k] * kBlockVoxels];
      if (top < 0.55f) {
        ++undecided;
        continue;
      }
      differ += a.labels[k] != b.labels[k];
    }
    EXPECT_EQ(differ, 0) << "seed " << seed;
    EXPECT_LE(undecided, static_cast<int>(a.labels.size() / 200)) << "seed " << seed;
    EXPECT_NEAR(s16.final()->primal_energy, s32.final()->primal_energy,
                1e-4 * std::abs(s32.final()->primal_energy));
    // 2 bytes instead of 4 for x^{ij} (3N²) and p (3S) per voxel.
    const std::int64_t voxels = 27 * kBlockVoxels;
    EXPECT_EQ(s32.state_bytes - s16.state_bytes, voxels * 2 * (3 * 25 + 3 * 10));
  }
}

TEST(HalfPrecision, CheckpointRoundTripAndResume) {
  testing::ScratchDir dir;
  const LabelingProblem p = Scene(4, 3);
  SolverOptions fixed = Options(true);
  fixed.max_iterations = 60;
  fixed.gap_tolerance = 0;
  fixed.check_interval = 20;
  const LabelingSolution full = Solve(fixed, p, nullptr);
  SolverOptions first = fixed;
  first.max_iterations = 40;
  first.checkpoint_interval = 40;
  first.checkpoint_path = dir / "h.ckpt";
  Solve(first, p, nullptr);
  const SolverState s = ReadCheckpoint(dir / "h.ckpt");
  EXPECT_TRUE(s.half);
  EXPECT_TRUE(s.xt.empty());
  EXPECT_EQ(s.xt_half.size(), 27u * kBlockVoxels * 3 * 16);
  WriteCheckpoint(dir / "again.ckpt", s);
  const SolverState t = ReadCheckpoint(dir / "again.ckpt");
  EXPECT_EQ(s.xt_half, t.xt_half);
  EXPECT_EQ(s.p_half, t.p_half);
  SolverOptions second = fixed;
  second.resume_from = dir / "h.ckpt";
  EXPECT_EQ(Solve(second, p, nullptr).soft, full.soft);
  // A half checkpoint resumed without the option is refused, naming the file and field.
  SolverOptions wrong = second;
  wrong.half_precision_storage = false;
  try {
    Solve(wrong, p, nullptr);
    ADD_FAILURE() << "resumed a half-precision checkpoint in single precision";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("h.ckpt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("half_precision_storage"), std::string::npos) << e.what();
  }
  // A half value that is not finite is rejected.
  SolverState bad = s;
  bad.xt_half[5] = 0x7e00;  // NaN
  WriteCheckpoint(dir / "nan.ckpt", bad);
  try {
    ReadCheckpoint(dir / "nan.ckpt");
    ADD_FAILURE();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semrec
