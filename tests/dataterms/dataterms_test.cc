// Data terms against hand-computed costs on single rays and a plane.
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "dataterms/tsdf.h"
#include "dataterms/unary_volume.h"
#include "dataterms/view_evidence.h"
#include "engine/core/errors.h"
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"
#include "tests/dataterms/plane_scene.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

TEST(DataTerms, TvFluxBandOnOneRayMatchesHandComputedCosts) {
  PlaneScene scene(2.05);  // surface exactly at the centre of voxel k = 20
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.band_voxels = 2.5;
  options.beta = 1.0;
  options.free_space_weight = 0.05;
  options.camera_free_radius_voxels = 0;  // k = 0 holds the camera (CameraCentreIsFreeSpace)
  options.near_free_fraction = 0;         // the view's clearance: its own test below
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  ASSERT_EQ(costs.num_labels, 2);
  // Column (4, 3): centres at x = y = -0.05, projecting to u = 8 - 0.4/z,
  // v = 6 - 0.4/z: inside the 16x12 image for z >= 0.4/6.
  for (int k = 0; k < scene.spec.dims.z(); ++k) {
    const double z = 0.05 + 0.1 * k;
    float expect_free = 0, expect_occ = 0;
    if (0.4 / z > 6) {
      // outside the field of view: no evidence
    } else if (z < 2.05 - 0.25) {
      expect_free = -0.05f;
    } else if (z < 2.05 - 1e-9) {
      expect_occ = 1.0f;
    } else if (z <= 2.05 + 0.25) {
      expect_occ = -1.0f;
    }
    EXPECT_NEAR(costs.Cost({4, 3, k}, 0), expect_free, 1e-6) << "k=" << k;
    EXPECT_NEAR(costs.Cost({4, 3, k}, 1), expect_occ, 1e-6) << "k=" << k;
  }
  EXPECT_EQ(costs.stats.valid_depth, 16 * 12);
}

// TV-Flux on the plane at 2.05 m with σ(d) = 0.02 · d²: 2σ(2.05) = 0.168 m
// is wider than the 1.5-voxel floor (0.15 m), band [1.882, 2.218].
constexpr double kNoisyHalfWidth = 2 * 0.02 * 2.05 * 2.05;
DataTermOptions NoisyTvFlux(double band_spread) {
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.band_voxels = 1.5;
  options.depth_sigma_per_m2 = 0.02;
  options.band_sigmas = 2;
  options.free_space_weight = 0.05;
  options.band_spread = band_spread;
  return options;
}

// Along the plane scene's ray: −0.05 to free space in front of the band, ±band_cost to
// occupied in it (in front of / behind 2.05 m), nothing behind it; hand-computed.
void ExpectNoisyBand(const PlaneScene& scene, const UnaryVolume& costs, double band_cost) {
  for (int k = 10; k < scene.spec.dims.z(); ++k) {
    const double z = 0.05 + 0.1 * k;
    double expect_free = 0, expect_occ = 0;
    if (z < 2.05 - kNoisyHalfWidth) {
      expect_free = -0.05;
    } else if (z < 2.05 - 1e-9) {
      expect_occ = band_cost;
    } else if (z <= 2.05 + kNoisyHalfWidth) {
      expect_occ = -band_cost;
    }
    EXPECT_NEAR(costs.Cost({4, 3, k}, 0), expect_free, 1e-6) << "k=" << k;
    EXPECT_NEAR(costs.Cost({4, 3, k}, 1), expect_occ, 1e-6) << "k=" << k;
  }
}

TEST(DataTerms, BandWidensWithTheDepthNoiseModel) {
  PlaneScene scene(2.05);
  DataTermOptions options = NoisyTvFlux(0);  // every voxel of the band ±β (the spread: next test)
  EXPECT_NEAR(options.BandM(2.05, 0.1), kNoisyHalfWidth, 1e-12);
  EXPECT_NEAR(options.BandM(0.5, 0.1), 0.15, 1e-12);  // near: the floor
  const UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  ExpectNoisyBand(scene, costs, 1.0);
  // k = 19 (z = 1.95) is 1 voxel in front: in the widened band, not carved.
  EXPECT_NEAR(costs.Cost({4, 3, 19}, 1), 1.0f, 1e-6);
  EXPECT_NEAR(costs.Cost({4, 3, 19}, 0), 0.0f, 1e-6);
  std::string why;
  options.depth_sigma_per_m2 = -1;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("depth_sigma_per_m2 = -1"), std::string::npos) << why;
}

TEST(DataTerms, SpreadBandIsWeightedByFloorOverHalfWidth) {
  // The band above spread over its width: β · (0.15 / 0.168)^p per voxel, p =
  // band_spread (p = 1: as much in all as a band at the floor). The
  // free-space reward in front of it is not scaled.
  PlaneScene scene(2.05);
  for (double p : {1.0, 0.5}) {
    SCOPED_TRACE(p);
    const DataTermOptions options = NoisyTvFlux(p);
    const double weight = std::pow(0.15 / kNoisyHalfWidth, p);
    EXPECT_NEAR(options.BandWeight(options.BandM(2.05, 0.1), 0.1), weight, 1e-12);
    EXPECT_EQ(options.BandWeight(options.BandM(0.5, 0.1), 0.1), 1.0);  // near: the band is at the floor
    ExpectNoisyBand(scene, AccumulateUnaries(scene.dataset, scene.spec, options), weight);
  }
  DataTermOptions options = NoisyTvFlux(0);
  EXPECT_EQ(options.BandWeight(options.BandM(2.05, 0.1), 0.1), 1.0);
  std::string why;
  options.band_spread = 1.5;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("band_spread = 1.5"), std::string::npos) << why;
}

TEST(DataTerms, SemanticClassCostsGoBehindTheSurface) {
  PlaneScene scene(2.05);
  scene.AddScores({0.1f, 0.6f, 0.3f, 0.0f, 0.0f});
  DataTermOptions options;  // semantic
  options.band_voxels = 2;
  options.class_depth_voxels = 2;
  options.class_offset_voxels = 0;    // the layer right behind the surface
  options.free_class_cost_mix = 1;    // free pays the mean (the seed's rule)
  options.class_cost_clamp = 4;
  options.class_weight = 1;
  options.class_precision_weighting = false;  // its factor: ClassLayerFollowsTheNoiseModel
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  ASSERT_EQ(costs.num_labels, 5);
  // Renormalized over non-ignored classes (all five here): p sums to 1.
  const double s_ground = -std::log(0.6), s_building = -std::log(0.3), s_other = 4.0;
  const double s_free = (s_ground + s_building + 2 * s_other) / 4;
  // k = 21: z = 2.15, behind the surface, inside the class layer.
  EXPECT_NEAR(costs.Cost({5, 4, 21}, 0), s_free, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 21}, 1), -1 + s_ground, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 21}, 2), -1 + s_building, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 21}, 3), -1 + s_other, 1e-5);
  // k = 19: in front of the surface: band only, no class cost.
  EXPECT_NEAR(costs.Cost({5, 4, 19}, 0), 0, 1e-6);
  for (int l = 1; l < 5; ++l) EXPECT_NEAR(costs.Cost({5, 4, 19}, l), 1, 1e-6);
  // k = 25: beyond band and class layer: occluded, nothing.
  for (int l = 0; l < 5; ++l) EXPECT_EQ(costs.Cost({5, 4, 25}, l), 0.0f);
  EXPECT_FALSE(costs.observed[costs.layout.Locate({5, 4, 25}).first * kDataBlockVoxels +
                              costs.layout.Locate({5, 4, 25}).second]);
}

TEST(DataTerms, ClassLayerTellsLabelsApartOnlyNearTheSurface) {
  // Band [2.00, 2.10]; class layer (2.10, 2.50], of which (2.10, 2.30] has
  // the labels' own costs and (2.30, 2.50] only "solid": every occupied label
  // pays the least class cost (ground's), free space the mean.
  PlaneScene scene(2.05);
  scene.AddScores({0.1f, 0.6f, 0.3f, 0.0f, 0.0f});
  DataTermOptions options;
  options.band_voxels = 0.5;
  options.class_offset_voxels = 0.5;
  options.class_depth_voxels = 4;
  options.class_label_depth_voxels = 2;
  options.free_class_cost_mix = 1;
  options.class_cost_clamp = 4;
  options.class_precision_weighting = false;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  const double s_ground = -std::log(0.6), s_building = -std::log(0.3), s_other = 4.0;
  const double s_free = (s_ground + s_building + 2 * s_other) / 4;
  for (int k : {21, 22}) {  // z = 2.15, 2.25
    EXPECT_NEAR(costs.Cost({5, 4, k}, 0), s_free, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 1), s_ground, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 2), s_building, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 4), s_other, 1e-5) << k;
  }
  for (int k : {23, 24}) {  // z = 2.35, 2.45
    EXPECT_NEAR(costs.Cost({5, 4, k}, 0), s_free, 1e-5) << k;
    for (int l = 1; l < 5; ++l) EXPECT_NEAR(costs.Cost({5, 4, k}, l), s_ground, 1e-5) << k << " " << l;
  }
  for (int l = 0; l < 5; ++l) EXPECT_EQ(costs.Cost({5, 4, 25}, l), 0.0f) << l;  // z = 2.55
  // A label depth beyond the layer is the whole layer.
  options.class_label_depth_voxels = 10;
  UnaryVolume whole = AccumulateUnaries(scene.dataset, scene.spec, options);
  EXPECT_NEAR(whole.Cost({5, 4, 24}, 2), s_building, 1e-5);
  options.class_label_depth_voxels = 0;
  std::string why;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("class_label_depth_voxels = 0"), std::string::npos) << why;
}

TEST(DataTerms, ClassLayerOffsetAndFreeCostMix) {
  PlaneScene scene(2.05);
  scene.AddScores({0.1f, 0.6f, 0.3f, 0.0f, 0.0f});
  DataTermOptions options;
  options.band_voxels = 2.5;          // band [1.80, 2.30]
  options.class_offset_voxels = 1.5;  // class layer (2.20, 2.40]
  options.class_depth_voxels = 2;
  options.free_class_cost_mix = 0.5;
  options.class_cost_clamp = 4;
  options.class_weight = 1;
  options.free_space_weight = 0.05;
  options.class_precision_weighting = false;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  const double s_ground = -std::log(0.6), s_building = -std::log(0.3), s_other = 4.0;
  const double mean = (s_ground + s_building + 2 * s_other) / 4;
  const double s_free = s_ground + 0.5 * (mean - s_ground);  // min + mix * (mean - min)
  // k = 21 (z = 2.15): band behind the surface, before the class layer.
  EXPECT_NEAR(costs.Cost({5, 4, 21}, 0), 0, 1e-6);
  for (int l = 1; l < 5; ++l) EXPECT_NEAR(costs.Cost({5, 4, 21}, l), -1, 1e-6);
  // k = 22 (z = 2.25): band and class layer.
  EXPECT_NEAR(costs.Cost({5, 4, 22}, 0), s_free, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 22}, 1), -1 + s_ground, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 22}, 2), -1 + s_building, 1e-5);
  // k = 23 (z = 2.35): beyond the band, still in the class layer: class costs only.
  EXPECT_NEAR(costs.Cost({5, 4, 23}, 0), s_free, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 23}, 1), s_ground, 1e-5);
  EXPECT_NEAR(costs.Cost({5, 4, 23}, 3), s_other, 1e-5);
  // k = 25 (z = 2.55): behind both: nothing.
  for (int l = 0; l < 5; ++l) EXPECT_EQ(costs.Cost({5, 4, 25}, l), 0.0f);
}

TEST(DataTerms, ClassLayerFollowsTheNoiseModel) {
  // σ(2.05) = 0.02 · 2.05² = 0.08405 m, 0.8405 voxels of 0.1 m. Precision
  // weighting scales the class costs by 1 / (1 + 0.8405); class_offset_sigmas
  // = 2 moves the layer to d + 2σ = 2.2181 m: (2.2181, 2.4181].
  PlaneScene scene(2.05);
  scene.AddScores({0.1f, 0.6f, 0.3f, 0.0f, 0.0f});
  DataTermOptions options;
  options.depth_sigma_per_m2 = 0.02;
  options.band_voxels = 1;
  options.band_sigmas = 1;            // band [1.966, 2.134]
  options.class_offset_voxels = 0.5;  // 0.05 m < 2σ: the sigmas decide
  options.class_offset_sigmas = 2;
  options.class_depth_voxels = 2;
  options.free_class_cost_mix = 0;    // free pays the best class cost
  options.class_cost_clamp = 4;
  options.class_weight = 1;
  const double sigma = 0.02 * 2.05 * 2.05;
  const double factor = 1.0 / (1.0 + sigma / 0.1);
  EXPECT_NEAR(options.ClassOffsetM(2.05, 0.1), 2 * sigma, 1e-12);
  EXPECT_NEAR(options.ClassOffsetM(0.5, 0.1), 0.05, 1e-12);  // near: the voxel floor
  EXPECT_NEAR(options.ClassPrecisionWeight(2.05, 0.1), factor, 1e-12);
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  const double s_ground = -std::log(0.6), s_building = -std::log(0.3);
  // k = 21 (z = 2.15): behind the band, before the layer: nothing.
  for (int l = 0; l < 5; ++l) EXPECT_EQ(costs.Cost({5, 4, 21}, l), 0.0f) << l;
  // k = 22, 23 (z = 2.25, 2.35): in the layer, scaled by the factor.
  for (int k : {22, 23}) {
    EXPECT_NEAR(costs.Cost({5, 4, k}, 0), factor * s_ground, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 1), factor * s_ground, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 2), factor * s_building, 1e-5) << k;
    EXPECT_NEAR(costs.Cost({5, 4, k}, 4), factor * 4.0, 1e-5) << k;
  }
  // k = 24 (z = 2.45): past the layer.
  for (int l = 0; l < 5; ++l) EXPECT_EQ(costs.Cost({5, 4, 24}, l), 0.0f) << l;
  options.class_offset_sigmas = -1;
  std::string why;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("class_offset_sigmas = -1"), std::string::npos) << why;
}

TEST(DataTerms, SkyOnlyAddsFreeSpaceEvidence) {
  PlaneScene scene(0.0);  // no depth anywhere
  scene.AddScores({0.7f, 0.1f, 0.1f, 0.05f, 0.05f});
  DataTermOptions options;
  options.sky_weight = 0.5;
  options.camera_free_radius_voxels = 0;  // k = 0 holds the camera
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  const double expected = 0.5 * (-std::log(0.7) - (-std::log(0.1)));  // γ·(σ_sky − min σ_i) < 0
  for (int k : {1, 10, 39}) {
    EXPECT_NEAR(costs.Cost({4, 3, k}, 0), expected, 1e-5) << k;
    for (int l = 1; l < 5; ++l) EXPECT_EQ(costs.Cost({4, 3, k}, l), 0.0f);
  }
  EXPECT_EQ(costs.Cost({4, 3, 0}, 0), 0.0f);  // outside the field of view
  EXPECT_EQ(costs.stats.sky, 16 * 12);
  EXPECT_EQ(costs.stats.missing_depth, 16 * 12);
}

TEST(DataTerms, CameraCentreIsFreeSpace) {
  // The camera sits at the origin; voxel centres (±0.05, ±0.05, 0.05) are
  // 0.087 m from it, the next ring in x (−0.15) 0.166 m. Layer k = 0 (z =
  // 0.05) lies outside the field of view (its centres project 8 px from the
  // principal point, off the 12-row image), so only the camera puts costs there.
  PlaneScene scene(2.05);
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.beta = 1.5;
  options.free_space_weight = 0.5;
  options.near_free_fraction = 0;  // the view's clearance: its own test below
  options.camera_free_radius_voxels = 1.0;
  options.camera_free_weight = 2.0;  // reward 2 · β = 3
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  for (const Eigen::Vector3i& ijk : {Eigen::Vector3i(4, 3, 0), Eigen::Vector3i(5, 3, 0),
                                    Eigen::Vector3i(4, 4, 0), Eigen::Vector3i(5, 4, 0)}) {
    EXPECT_FLOAT_EQ(costs.Cost(ijk, 0), -3.0f) << ijk.transpose();
    EXPECT_EQ(costs.Cost(ijk, 1), 0.0f) << ijk.transpose();
    const auto [b, v] = costs.layout.Locate(ijk);
    EXPECT_EQ(costs.observed[static_cast<size_t>(b) * kDataBlockVoxels + v], 1);
  }
  EXPECT_EQ(costs.Cost({3, 3, 0}, 0), 0.0f);
  // (−0.05, −0.05, 0.15): 0.166 m away, in view in front of the plane's band.
  EXPECT_FLOAT_EQ(costs.Cost({4, 3, 1}, 0), -0.5f);
  // Two voxels of radius reach the next ring, not the one after (0.25 m).
  options.camera_free_radius_voxels = 2.0;
  costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  EXPECT_FLOAT_EQ(costs.Cost({3, 3, 0}, 0), -3.0f);
  EXPECT_FLOAT_EQ(costs.Cost({4, 3, 1}, 0), -3.5f);
  EXPECT_EQ(costs.Cost({2, 3, 0}, 0), 0.0f);
  // A camera far outside the grid touches nothing (and does not overflow).
  scene.dataset.views[0].cam_from_world =
      Rigid3d(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0, 0, -1e12));
  costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  EXPECT_EQ(costs.Cost({4, 3, 0}, 0), 0.0f);
  options.camera_free_radius_voxels = -1;
  std::string why;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("camera_free_radius_voxels = -1"), std::string::npos) << why;
  options.camera_free_radius_voxels = 1;
  options.camera_free_weight = 0;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("camera_free_weight = 0"), std::string::npos) << why;
}

TEST(DataTerms, PixelsWithoutDepthSeeFreeSpaceAsNearAsTheirViewMeasuredNothing) {
  // Left half (x < 8) measured: depth 1.0 + 0.1·y, confidence 0.25 + 0.05·x;
  // right half without depth. Median of the 96 measured depths (index 47 of
  // the sorted values, 8 per row): row 5, 1.5 m; median confidence (index 48,
  // 12 per column): column 4, 0.45. With fraction 0.6 and weight 2 every ray
  // is free up to 0.9 m with at least −2 · β · 0.45; the right half's rays
  // end there.
  PlaneScene scene(0.0);
  FloatImage depth(16, 12, {"Z"}, 0.0f);
  FloatImage confidence(16, 12, {"C"}, 0.0f);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 8; ++x) {
      depth.at(x, y) = 1.0f + 0.1f * y;
      confidence.at(x, y) = 0.25f + 0.05f * x;
    }
  WriteDepthMap(scene.dataset.views[0].depth_path, depth);
  scene.dataset.views[0].confidence_path = scene.dir / "v.confidence.exr";
  WriteConfidenceMap(scene.dataset.views[0].confidence_path, confidence);
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.free_space_weight = 0.8;
  options.near_free_fraction = 0.6;
  options.near_free_percentile = 50;
  options.camera_free_radius_voxels = 0;
  options.camera_free_weight = 2;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  // Column (6, 3): centre (0.15, −0.05), u = 8 + 1.2 / z > 8 (the right half),
  // inside the image from z = 0.25 (k = 2) on (z = 0.15 projects to its edge).
  const float expect = -2.0f * 0.45f;  // β = 1
  for (int k = 2; k <= 8; ++k) EXPECT_NEAR(costs.Cost({6, 3, k}, 0), expect, 1e-6) << k;
  for (int k = 9; k < scene.spec.dims.z(); ++k) EXPECT_EQ(costs.Cost({6, 3, k}, 0), 0.0f) << k;
  for (int k = 0; k < scene.spec.dims.z(); ++k) EXPECT_EQ(costs.Cost({6, 3, k}, 1), 0.0f) << k;
  // Column (2, 3), centre (−0.25, −0.05), u = 8 − 2 / z: the measured half.
  // z = 0.35 projects to (2, 4), depth 1.4, band front 1.1, confidence 0.35:
  // in the clearance the stronger reward, 2 · β · 0.45 over 0.8 · 0.35; z = 0.95
  // projects to (5, 5), depth 1.5, band front 1.2: past the clearance, the
  // pixel's own 0.8 · 0.5.
  EXPECT_NEAR(costs.Cost({2, 3, 3}, 0), -0.9f, 1e-6);
  EXPECT_NEAR(costs.Cost({2, 3, 9}, 0), -0.8f * 0.5f, 1e-6);
  // The same rule, voxel by voxel, from the public per-(view, voxel) rule.
  const ViewEvidence ev = PrepareViewEvidence(scene.dataset, scene.dataset.views[0], options);
  EXPECT_NEAR(ev.near_free_depth, 0.9f, 1e-6);
  EXPECT_NEAR(ev.near_free_weight, 0.45f, 1e-6);
  float out[2] = {0, 0};
  EXPECT_TRUE(AddViewCosts(ev, 5 * 16 + 12, 0.85, 0.1, options, 2, out, 1));
  EXPECT_FALSE(AddViewCosts(ev, 5 * 16 + 12, 0.95, 0.1, options, 2, out, 1));
  EXPECT_NEAR(out[0], expect, 1e-6);
  // Off: the unmeasured half says nothing.
  options.near_free_fraction = 0;
  costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  for (int k = 0; k < scene.spec.dims.z(); ++k) EXPECT_EQ(costs.Cost({6, 3, k}, 0), 0.0f) << k;
  options.near_free_fraction = 1.5;
  std::string why;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("near_free_fraction = 1.5"), std::string::npos) << why;
}

TEST(DataTerms, ClearanceRewardsFreeSpaceOnEveryRay) {
  // A wide view (160x120, f = 8) of the plane at 2.05 m: the blocks next to
  // the camera lie inside the image, in front of one uniform band, so they
  // are settled without their voxels (and must still see the clearance).
  // z_near = 2.05 (every depth), clearance 0.5 · 2.05 = 1.025 m; reward
  // 10 · β · 1 (confidence 1) there, free_space_weight beyond, to the band
  // front 2.05 − 3 voxels.
  PlaneScene scene(2.05, 160, 120);
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.camera_free_radius_voxels = 0;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  for (int k = 0; k <= 9; ++k) EXPECT_FLOAT_EQ(costs.Cost({4, 3, k}, 0), -10.0f) << k;
  for (int k = 10; k <= 16; ++k) EXPECT_FLOAT_EQ(costs.Cost({4, 3, k}, 0), -0.9f) << k;
  EXPECT_FLOAT_EQ(costs.Cost({4, 3, 18}, 1), 1.0f);  // the band, in front of d
}

TEST(DataTerms, InvalidDepthsAreSkippedAndCounted) {
  PlaneScene scene(2.05);
  FloatImage depth = ReadDepthMap(scene.dataset.views[0].depth_path);
  depth.at(0, 0) = 0.0f;
  depth.at(1, 0) = 5000.0f;  // beyond max_depth_m
  depth.at(2, 0) = 0.0f;
  WriteDepthMap(scene.dataset.views[0].depth_path, depth);
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  options.max_depth_m = 100;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  EXPECT_EQ(costs.stats.missing_depth, 2);
  EXPECT_EQ(costs.stats.beyond_max, 1);
  EXPECT_EQ(costs.stats.valid_depth, 16 * 12 - 3);
}

TEST(DataTerms, PlaneIsWhereTheOccupiedCostChangesSign) {
  // A slanted configuration: the camera looks at the plane z = 1.23 from a
  // rotated pose; along every column the occupied cost turns negative within
  // one voxel of the plane.
  PlaneScene scene(1.23, 32, 24);
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  int columns = 0;
  for (int i = 2; i < 8; ++i)
    for (int j = 2; j < 6; ++j) {
      int first_negative = -1;
      for (int k = 0; k < scene.spec.dims.z() && first_negative < 0; ++k)
        if (costs.Cost({i, j, k}, 1) < 0) first_negative = k;
      ASSERT_GE(first_negative, 0);
      const double z = 0.05 + 0.1 * first_negative;
      EXPECT_NEAR(z, 1.23, 0.1 + 1e-9) << i << "," << j;
      ++columns;
    }
  EXPECT_EQ(columns, 24);
}

TEST(DataTerms, SameCostsForAnyThreadCount) {
  PlaneScene scene(2.0);
  scene.AddScores({0.2f, 0.3f, 0.3f, 0.1f, 0.1f});
  scene.spec.dims = {30, 30, 40};
  scene.spec.origin_m = {-1.5, -1.5, 0.05};
  DataTermOptions options;
  UnaryVolume one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = AccumulateUnaries(scene.dataset, scene.spec, options);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = AccumulateUnaries(scene.dataset, scene.spec, options);
  }
  EXPECT_EQ(one.costs, two.costs);
  EXPECT_EQ(one.observed, two.observed);
}

TEST(DataTerms, ManyViewsMatchAVoxelByVoxelReference) {
  // The blocked, batched accumulation against the plainest second
  // implementation: every voxel centre projected with Camera::Project into
  // every view, its pixel's costs added with AddViewCosts in view order.
  PlaneScene scene(2.0);
  scene.AddScores({0.3f, 0.3f, 0.2f, 0.1f, 0.1f});
  AddTurnedView(&scene, 0.2, {0.1, 0.0, 0.2}, 1.7f);
  AddTurnedView(&scene, -0.3, {-0.2, 0.1, 0.4}, 2.3f);
  for (size_t k = 1; k < scene.dataset.views.size(); ++k)
    scene.dataset.views[k].scores_path = scene.dataset.views[0].scores_path;
  scene.spec.dims = {20, 16, 40};
  scene.spec.origin_m = {-0.95, -0.75, 0.05};
  DataTermOptions options;
  const int n = scene.dataset.labels.size();
  const std::vector<ViewEvidence> evidence = {
      PrepareViewEvidence(scene.dataset, scene.dataset.views[0], options),
      PrepareViewEvidence(scene.dataset, scene.dataset.views[1], options),
      PrepareViewEvidence(scene.dataset, scene.dataset.views[2], options)};
  const Camera& cam = scene.dataset.cameras.at(1);
  for (const double budget_mib : {1e-6, 512.0}) {  // one view per batch, all views at once
    options.evidence_budget_mib = budget_mib;
    const UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
    int voxels = 0, equal = 0, observed = 0;
    for (int k = 0; k < scene.spec.dims.z(); ++k)
      for (int j = 0; j < scene.spec.dims.y(); ++j)
        for (int i = 0; i < scene.spec.dims.x(); ++i) {
          std::vector<float> expected(n, 0.0f);
          bool said = false;
          for (size_t vi = 0; vi < evidence.size(); ++vi) {
            const Eigen::Vector3d p =
                scene.dataset.views[vi].cam_from_world * scene.spec.VoxelCenter({i, j, k});
            if (p.z() <= 0) continue;
            const Eigen::Vector2d px = cam.Project(p);
            if (!(px.x() >= 0 && px.y() >= 0 && px.x() < cam.width && px.y() < cam.height))
              continue;
            const int pixel = static_cast<int>(px.y()) * cam.width + static_cast<int>(px.x());
            said |= AddViewCosts(evidence[vi], pixel, p.z(), scene.spec.voxel_size_m, options, n,
                                 expected.data(), 1);
          }
          bool same = said == (costs.observed[costs.layout.Locate({i, j, k}).first *
                                                  kDataBlockVoxels +
                                              costs.layout.Locate({i, j, k}).second] != 0);
          for (int l = 0; l < n; ++l)
            same = same && std::abs(costs.Cost({i, j, k}, l) - expected[l]) <= 1e-5f;
          ++voxels;
          equal += same;
          observed += said;
        }
    // Pixel and band edges are decided in different arithmetic (K-space steps
    // vs Camera::Project per voxel, float vs double depth): allow a few
    // voxels on an edge to differ, no more.
    EXPECT_GT(observed, voxels / 2) << budget_mib;
    EXPECT_GE(equal, voxels - voxels / 200) << budget_mib << ": " << voxels - equal << " differ";
  }
}

TEST(DataTerms, BatchesAndThreadsDoNotChangeTheSums) {
  PlaneScene scene(2.0);
  scene.AddScores({0.2f, 0.3f, 0.3f, 0.1f, 0.1f});
  for (int k = 0; k < 4; ++k) AddTurnedView(&scene, 0.1 * k, {0.05 * k, 0, 0.1 * k}, 1.8f + 0.1f * k);
  for (size_t k = 1; k < scene.dataset.views.size(); ++k)
    scene.dataset.views[k].scores_path = scene.dataset.views[0].scores_path;
  scene.spec.dims = {30, 30, 40};
  scene.spec.origin_m = {-1.5, -1.5, 0.05};
  for (const DataTermKind kind : {DataTermKind::kSemantic, DataTermKind::kTvFlux}) {
    DataTermOptions options;
    options.kind = kind;
    UnaryVolume all = AccumulateUnaries(scene.dataset, scene.spec, options);
    options.evidence_budget_mib = 1e-6;  // one view per batch
    UnaryVolume single;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      single = AccumulateUnaries(scene.dataset, scene.spec, options);
    }
    EXPECT_EQ(all.costs, single.costs);
    EXPECT_EQ(all.observed, single.observed);
  }
  DataTermOptions tsdf;
  tsdf.kind = DataTermKind::kTsdf;
  const TsdfVolume all = IntegrateTsdf(scene.dataset, scene.spec, tsdf);
  tsdf.evidence_budget_mib = 1e-6;
  const TsdfVolume single = IntegrateTsdf(scene.dataset, scene.spec, tsdf);
  EXPECT_EQ(all.tsdf, single.tsdf);
  EXPECT_EQ(all.weight, single.weight);
}

TEST(DataTerms, NoViewsGiveZeroCostsAndAnUnobservedTsdf) {
  // The cost arrays are initialized by the blocks' first visit, which must
  // happen without any view too.
  PlaneScene scene(2.0);
  scene.dataset.views.clear();
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  const UnaryVolume costs = AccumulateUnaries(scene.dataset, scene.spec, options);
  ASSERT_FALSE(costs.costs.empty());
  for (float c : costs.costs) ASSERT_EQ(c, 0.0f);
  for (std::uint8_t o : costs.observed) ASSERT_EQ(o, 0);
  options.kind = DataTermKind::kTsdf;
  const TsdfVolume tsdf = IntegrateTsdf(scene.dataset, scene.spec, options);
  for (float t : tsdf.tsdf) ASSERT_EQ(t, 1.0f);
  for (float w : tsdf.weight) ASSERT_EQ(w, 0.0f);
}

// σ = min(−ln p, clamp) over the whole range of p, against the double
// logarithm of the same renormalized float probabilities.
TEST(ViewEvidence, ClassCostsMatchTheLogarithm) {
  PlaneScene scene(2.0, 64, 64);
  const Camera& cam = scene.dataset.cameras.at(1);
  FloatImage scores(cam.width, cam.height, {"sky", "ground", "building", "vegetation", "clutter"});
  const int pixels = cam.width * cam.height;
  for (int i = 0; i < pixels; ++i) {
    // p from 1 down to e^-5 (below the clamp's e^-4), exact 1 and 0, and,
    // densely, [0.70, 0.72]: around √½, where the series is summed farthest.
    const float p = i == 0   ? 1.0f
                    : i == 1 ? 0.0f
                    : i % 2  ? 0.70f + 0.02f * static_cast<float>(i) / pixels
                             : std::exp(-5.0f * static_cast<float>(i) / pixels);
    float* px = &scores.data[static_cast<size_t>(i) * 5];
    px[0] = 0.0f;
    px[1] = p;
    px[2] = 1.0f - p;
    px[3] = px[4] = 0.0f;
  }
  scene.dataset.views[0].scores_path = scene.dir / "v.scores.exr";
  WriteExr(scene.dataset.views[0].scores_path, scores);
  DataTermOptions options;
  const ViewEvidence ev = PrepareViewEvidence(scene.dataset, scene.dataset.views[0], options);
  const double clamp = options.class_cost_clamp;
  const auto expected = [&](float p, float total) {
    const float q = p / total;  // as the term renormalizes
    return q > 0 ? std::min(-std::log(static_cast<double>(q)), clamp) : clamp;
  };
  // In units of the float spacing at the exact value: 2.6 (every float p in
  // [e^-4, 1] is within 2.51 of them, measured; a series one term short is
  // off by up to 3.2, around √½).
  double worst_ulp = 0;
  for (int i = 0; i < pixels; ++i) {
    const float* px = &scores.data[static_cast<size_t>(i) * 5];
    const float total = px[1] + px[2];
    for (int l : {1, 2}) {
      const double want = expected(px[l], total);
      const double got = ev.class_cost[static_cast<size_t>(i) * 5 + l];
      const float w = static_cast<float>(want);
      const double ulp = std::max(std::nextafter(w, INFINITY) - w, std::numeric_limits<float>::denorm_min());
      worst_ulp = std::max(worst_ulp, std::fabs(got - want) / ulp);
      ASSERT_LE(std::fabs(got - want), 2.6 * ulp) << "pixel " << i << " label " << l << " p " << px[l];
    }
    for (int l : {3, 4}) ASSERT_EQ(ev.class_cost[static_cast<size_t>(i) * 5 + l], clamp);
  }
  RecordProperty("worst_ulp", std::to_string(worst_ulp));
}

// A pixel whose whole mass is on ignored classes says nothing about classes
// (costs 0, no sky); beside it, the ignored channel only drops out of the
// renormalization.
TEST(ViewEvidence, IgnoredClassesOnlyDropOut) {
  PlaneScene scene(2.0);
  ExternalClass void_class;
  void_class.name = "void";
  void_class.target = ExternalTarget::kIgnore;
  scene.dataset.labels.MapExternal(void_class);
  const Camera& cam = scene.dataset.cameras.at(1);
  FloatImage scores(cam.width, cam.height, {"sky", "ground", "building", "vegetation", "clutter", "void"}, 0.0f);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (x < cam.width / 2) {
        scores.at(x, y, 5) = 1.0f;  // all on void
      } else {
        scores.at(x, y, 1) = 0.3f;  // ground 0.3, building 0.3, void 0.4
        scores.at(x, y, 2) = 0.3f;
        scores.at(x, y, 5) = 0.4f;
      }
    }
  scene.dataset.views[0].scores_path = scene.dir / "v.scores.exr";
  WriteExr(scene.dataset.views[0].scores_path, scores);
  const ViewEvidence ev = PrepareViewEvidence(scene.dataset, scene.dataset.views[0], DataTermOptions{});
  const double clamp = DataTermOptions{}.class_cost_clamp;
  for (int l = 0; l < 5; ++l) EXPECT_EQ(ev.ClassCost(2, 3, l), 0.0f) << l;
  EXPECT_EQ(ev.sky_cost[3 * cam.width + 2], 0.0f);
  EXPECT_EQ(ev.stats.sky, 0);
  EXPECT_NEAR(ev.ClassCost(12, 3, 1), std::log(2.0), 1e-6);  // 0.3 / 0.6
  EXPECT_NEAR(ev.ClassCost(12, 3, 2), std::log(2.0), 1e-6);
  EXPECT_EQ(ev.ClassCost(12, 3, 3), clamp);
}

TEST(ViewEvidence, ValuesThatAreNotProbabilitiesNameThePixelAndChannel) {
  for (const float bad : {-0.25f, std::numeric_limits<float>::quiet_NaN(),
                          std::numeric_limits<float>::infinity()}) {
    PlaneScene scene(2.0);
    const Camera& cam = scene.dataset.cameras.at(1);
    FloatImage scores(cam.width, cam.height, {"sky", "ground", "building", "vegetation", "clutter"}, 0.2f);
    scores.at(5, 3, 2) = bad;
    scene.dataset.views[0].scores_path = scene.dir / "v.scores.exr";
    WriteExr(scene.dataset.views[0].scores_path, scores);
    try {
      PrepareViewEvidence(scene.dataset, scene.dataset.views[0], DataTermOptions{});
      FAIL() << bad;
    } catch (const ValueError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("v.scores.exr"), std::string::npos) << what;
      EXPECT_NE(what.find("pixel (5, 3)"), std::string::npos) << what;
      EXPECT_NE(what.find("'building'"), std::string::npos) << what;
    }
  }
}

TEST(DataTerms, BadMapsFailNamingTheFile) {
  PlaneScene scene(2.0);
  // Depth of the wrong size.
  WriteDepthMap(scene.dataset.views[0].depth_path, FloatImage(15, 12, {"Z"}, 1.0f));
  DataTermOptions options;
  options.kind = DataTermKind::kTvFlux;
  try {
    AccumulateUnaries(scene.dataset, scene.spec, options);
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("v.depth.exr"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("15x12"), std::string::npos) << e.what();
  }
  PlaneScene semantic(2.0);
  options.kind = DataTermKind::kSemantic;
  EXPECT_THROW(AccumulateUnaries(semantic.dataset, semantic.spec, options), ValueError);
  semantic.AddScores({0.5f, 0.5f}, {"sky", "roof"});
  try {
    AccumulateUnaries(semantic.dataset, semantic.spec, options);
    FAIL();
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("'roof'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("v.scores.exr"), std::string::npos) << e.what();
  }
}

TEST(DataTerms, OptionsNameTheBadField) {
  DataTermOptions options;
  options.band_voxels = -1;
  std::string why;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("band_voxels = -1"), std::string::npos) << why;
  options = {};
  options.free_space_weight = 2;
  EXPECT_FALSE(options.Check(&why));
  EXPECT_NE(why.find("free_space_weight"), std::string::npos) << why;
  EXPECT_THROW(ParseDataTermKind("fancy"), ValueError);
  EXPECT_EQ(ParseDataTermKind("tsdf"), DataTermKind::kTsdf);
}

TEST(Tsdf, PlaneGivesTheClosedFormTruncatedDistance) {
  PlaneScene scene(2.05);
  for (const bool carve : {false, true}) {
    DataTermOptions options;
    options.tsdf_truncation_voxels = 2.5;
    options.tsdf_space_carving = carve;
    TsdfVolume tsdf = IntegrateTsdf(scene.dataset, scene.spec, options);
    for (int k = 0; k < scene.spec.dims.z(); ++k) {
      const double z = 0.05 + 0.1 * k, sdf = 2.05 - z;
      const auto [b, v] = tsdf.layout.Locate({5, 4, k});
      const size_t i = static_cast<size_t>(b) * kDataBlockVoxels + v;
      if (std::abs(sdf) <= 0.25) {
        EXPECT_NEAR(tsdf.tsdf[i], sdf / 0.25, 1e-5) << k;
        EXPECT_EQ(tsdf.weight[i], 1.0f);
      } else if (sdf > 0.25 && carve) {
        // Carved: in front of the band, observed free at the truncated +1
        // (k = 0, z = 0.05, projects to u = 8 + 8 · 0.05 / z = 16: outside).
        if (k == 0) continue;
        EXPECT_EQ(tsdf.tsdf[i], 1.0f) << k;
        EXPECT_EQ(tsdf.weight[i], 1.0f) << k;
      } else {
        EXPECT_EQ(tsdf.weight[i], 0.0f) << k;
      }
    }
    LabeledVolume volume = TsdfToVolume(tsdf);
    EXPECT_EQ(volume.GetLabel({5, 4, 2}), 0) << carve;
    EXPECT_EQ(volume.GetLabel({5, 4, 19}), 0) << carve;
    EXPECT_EQ(volume.GetLabel({5, 4, 21}), 1) << carve;
    // Behind the band nothing was observed: occupied only when carved (no
    // view saw through it), free otherwise.
    EXPECT_EQ(volume.GetLabel({5, 4, 30}), carve ? 1 : 0) << carve;
  }
}

}  // namespace
}  // namespace semrec
