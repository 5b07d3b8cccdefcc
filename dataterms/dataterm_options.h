// Options of the volumetric data terms (docs/dataterms.md derives each term
// and says why the defaults are what they are).
//
//   DataTermOptions options;                 // semantic term, band of 3 voxels
//   options.kind = DataTermKind::kTvFlux;
//   std::string why;  if (!options.Check(&why)) throw ValueError(why);
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace semrec {

enum class DataTermKind {
  kTvFlux,    // two labels: free / occupied, band around each depth (seed Eq. 2)
  kSemantic,  // all labels: band + class costs behind the surface + sky (Eq. 10, 11)
  kTsdf,      // weighted truncated signed distance (the usual fusion baseline)
};

std::string_view DataTermKindName(DataTermKind kind);
// Throws ValueError naming the value and the accepted names.
DataTermKind ParseDataTermKind(std::string_view name);

struct DataTermOptions {
  // Which data term to accumulate.
  DataTermKind kind = DataTermKind::kSemantic;
  // Least half-width of the band around each measured depth, in voxels (> 0).
  // The band is δ(d) = max(band_voxels · voxel, band_sigmas · σ(d)): a voxel
  // floor for precise depths, the noise model for far ones.
  double band_voxels = 3.0;
  // Depth noise model σ(d) = depth_sigma_per_m2 · d² (metres; stereo/MVS
  // error grows with the square of the depth), >= 0; 0 = band in voxels only.
  // The default, 5 cm at 10 m and 1.25 m at 50 m, is a typical MVS figure
  // (and semrec synth's default noise); set it to your sensor's.
  double depth_sigma_per_m2 = 0.0005;
  // Half-width of the band in noise standard deviations (> 0): 2σ keeps 95% of
  // the measurements of a surface inside its band, so that the free-space
  // reward in front of the band does not carve surfaces seen from far.
  double band_sigmas = 2.0;
  // Weight β of the band costs per view and pixel (> 0).
  double beta = 1.0;
  // Weight of the class costs σ_i relative to the band (>= 0).
  double class_weight = 1.0;
  // Depth behind the measured surface that receives the class costs, in
  // voxels (> 0); the class costs go to (d + offset, d + offset + class_depth].
  double class_depth_voxels = 3.0;
  // How much of that layer, from its start, tells the labels apart, in
  // voxels (> 0; class_depth_voxels or more = the whole layer). Deeper, the
  // layer says only "solid": every occupied label pays the pixel's least
  // class cost, free space its σ_0. A class holds near the surface the pixel
  // sees, while a ray that goes on behind a facade's foot passes into the
  // ground: a whole layer of "building" put the footprints 1–2 voxels into
  // the terrain; 0.5 lets ground climb into buildings (docs/dataterms.md,
  // "Labels near the surface, solid deeper").
  double class_label_depth_voxels = 1.5;
  // Where the class layer starts behind the measured depth, in voxels (>= 0):
  // offset = max(class_offset_voxels · voxel, class_offset_sigmas · σ(d)).
  // 0: the layer starts at d. Its class costs favour occupied a little (free
  // pays more, see free_class_cost_mix), which can leak in front of noisy
  // surfaces; 1 voxel kept that bias inside the solid, but with the labelled
  // part (above) 0 gave miou +0.003 to +0.005 on three towns (mostly less
  // fill under cars, whose layers now end 1 voxel higher) and CamVid
  // reproj_miou +0.002 (docs/dataterms.md, "Labels near the surface, solid
  // deeper").
  double class_offset_voxels = 0.0;
  // The same offset in noise standard deviations (>= 0). 0: a far view's
  // layer is not pushed 2σ (metres) behind its depth, where it lands past
  // thin solids and, at a facade's foot, under the terrain (docs/dataterms.md,
  // "Why these defaults").
  double class_offset_sigmas = 0.0;
  // Weight each pixel's class costs by 1 / (1 + σ(d) / voxel): a view whose
  // depth is uncertain by many voxels cannot say which voxels its class
  // belongs to, so precise (near) views decide the labels where they see.
  bool class_precision_weighting = true;
  // How far a pixel's band is spread over its width, in [0, 1]: its cost is
  // β·w·min(1, floor / δ(d))^band_spread, floor = band_voxels · voxel. A band
  // at the floor keeps β per voxel. With 0 every voxel of a far view's band,
  // of half-width 2σ(d), says as much as a near view's, and its back half says
  // "occupied" deeper than a crown's underside; with 1 the whole band says as
  // much as one at the floor, and roofs that only far views see sink. 0.35:
  // miou +0.012 and +0.014 on two towns (docs/dataterms.md, "A band spread
  // over its width").
  double band_spread = 0.35;
  // Weight γ of the sky term (>= 0): a pixel whose best class is sky rewards
  // free space along its whole ray by γ·min(0, σ_sky − min_{i≠sky} σ_i).
  double sky_weight = 0.5;
  // Reward of free space in front of the band, per view (>= 0, < beta so that
  // one outlier depth cannot outvote the band of a surface near views see; a
  // far view's spread band, β·s(d), can be below it: band_spread). 0.9
  // rather than a token value: open spaces seen only from far (courtyards seen
  // from the air) need it to stay open against the smoothness, and it trims
  // the voxel of fat that noisy far views leave on facades.
  double free_space_weight = 0.9;
  // A view's clearance, as a fraction of how near it measured anything, in
  // [0, 1] (0 = off): camera depths z < near_free_fraction · z_near, z_near
  // the near_free_percentile-th percentile of the view's measured depths, are
  // free space along the ray of every pixel with a positive weight or without
  // a depth (in front of its band, if it has one; a depth of weight 0 says
  // nothing), rewarded by camera_free_weight · β times the view's median
  // confidence (or the pixel's own free-space reward, if stronger; sky
  // pixels with sky_weight 0 count as pixels without depth). Without it the space
  // right in front of a camera that few views see is left to the smoothness,
  // which buried CamVid's first cameras in ground (docs/dataterms.md, "Free
  // space at the cameras").
  double near_free_fraction = 0.5;
  // The percentile of a view's measured depths that gives z_near, in [0, 100].
  double near_free_percentile = 2.0;
  // Free space around each camera centre, radius in voxels (>= 0; 0 = off): a
  // camera is in free space, so every voxel whose centre lies within this
  // radius of a view's centre gets camera_free_weight · β from that view (a
  // camera inside an occupied voxel renders that label everywhere).
  double camera_free_radius_voxels = 2.0;
  // Weight of the free space at the cameras (the clearance and the ball), in
  // units of β per view (> 0). 10 makes them near-constraints: a voxel in a
  // view's clearance is crossed by thousands of its rays (the projection
  // samples it once), and a camera's own place is certainly empty; weights
  // 10, 100 and 1000 on the ball gave the same CamVid reproj_miou to four
  // digits (docs/dataterms.md).
  double camera_free_weight = 10.0;
  // Class cost of free space in the class layer: σ_0 = min_i σ_i + free_class_cost_mix ·
  // (mean_i σ_i − min_i σ_i), in [0, 1]. 1 is the seed's mean; any value above 0
  // rewards occupied over free behind every depth and, with noisy depths,
  // fattens surfaces; 0 leaves occupancy to the band alone and thins poles
  // (docs/dataterms.md, "Why these defaults").
  double free_class_cost_mix = 0.5;
  // Largest class cost σ_i = −log p_i (> 0): a confident mistake costs at most this.
  double class_cost_clamp = 4.0;
  // Depths beyond this are skipped and counted (> 0, metres).
  double max_depth_m = 1000.0;
  // Weight pixels by the depth confidence map when the view has one.
  bool use_confidence = true;
  // Memory for the evidence of the views accumulated together, MiB (> 0):
  // consecutive views whose per-pixel evidence fits are loaded (in parallel)
  // and each block visits them at once, so the cost arrays pass through the
  // cache once per batch instead of once per view. At least one view per
  // batch; the result does not depend on it (docs/dataterms.md, "Accumulation").
  double evidence_budget_mib = 512.0;
  // TSDF only: truncation distance in voxels (> 0).
  double tsdf_truncation_voxels = 3.0;
  // TSDF only: VDBFusion's space carving: voxels between the camera and the
  // truncation band are integrated as free (+1), so every voxel a camera sees
  // through is observed; TsdfToVolume then labels the voxels no view observed
  // (the unseen inside of solids) occupied instead of free.
  bool tsdf_space_carving = true;

  // The band half-width δ(d) and the noise σ(d) at measured depth d, metres.
  double DepthSigmaM(double depth_m) const { return depth_sigma_per_m2 * depth_m * depth_m; }
  double BandM(double depth_m, double voxel_size_m) const;
  // The factor of the band cost β·w of a band of half-width band_m (BandM of
  // the pixel's depth): 1 at the floor or with band_spread 0.
  double BandWeight(double band_m, double voxel_size_m) const;
  // Where the class layer starts behind the measured depth d, metres.
  double ClassOffsetM(double depth_m, double voxel_size_m) const;
  // How much of the class layer has the labels' own costs, voxels: the
  // labelled part, at most the whole layer.
  double LabelledClassDepthVoxels() const;
  // The factor of a pixel's class costs at measured depth d (1 without
  // class_precision_weighting).
  double ClassPrecisionWeight(double depth_m, double voxel_size_m) const;

  // False with *why naming the field, its value and the rule it breaks.
  bool Check(std::string* why) const;
  nlohmann::json ToJson() const;
};

}  // namespace semrec
