// The weighted truncated signed distance baseline (Curless–Levoy, as
// VDBFusion and Open3D compute it): per voxel, the running weighted mean of
// clamp((d − z) / μ, −1, 1) over the views whose measurement lies within the
// truncation μ of the voxel (d − z ≥ −μ and ≤ μ), with the pixel confidence
// as weight. Positive in front of surfaces, negative behind; the surface is
// the zero level set where weight > 0. With space carving (VDBFusion's
// option) voxels in front of the band are integrated as +1 too.
//
//   TsdfVolume tsdf = IntegrateTsdf(dataset, spec, options);
//   LabeledVolume volume = TsdfToVolume(tsdf, LabelSet::DefaultUrban().Find("building"));
#pragma once

#include <vector>

#include "dataterms/block_volume.h"
#include "dataterms/dataterm_options.h"
#include "dataterms/unary_volume.h"
#include "engine/dataset/dataset.h"
#include "engine/volume/labeled_volume.h"

namespace semrec {

struct TsdfVolume {
  BlockLayout layout;
  double truncation_m = 0;
  BlockFloats tsdf;    // b * kDataBlockVoxels + v, in [−1, 1]; 1 where unobserved
  BlockFloats weight;  // same layout; 0 = unobserved
  bool space_carving = false;  // integrated with DataTermOptions::tsdf_space_carving
  ViewEvidenceStats stats;
};

// Deterministic like AccumulateUnaries, and like it reads the views' files or
// `maps`. Throws ValueError for invalid options or bad maps.
TsdfVolume IntegrateTsdf(const Dataset& dataset, const GridSpec& spec,
                         const DataTermOptions& options, const ViewProgress& progress = {},
                         const ViewMapSource& maps = {});

// Two labels {free, occupied}: occupied where weight > 0 and tsdf < 0, and,
// when the volume was carved, where weight = 0 (no view saw through it); the
// occupancy x^occupied = clamp(0.5 − tsdf / 2, 0, 1) where observed (so its
// 0.5 level set is the TSDF's zero crossing), else 1 if carved and 0 if not.
LabeledVolume TsdfToVolume(const TsdfVolume& tsdf, const std::string& occupied_name = "occupied");

}  // namespace semrec
