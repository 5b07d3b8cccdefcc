#include "dataterms/dataterm_options.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/errors.h"

namespace semrec {

std::string_view DataTermKindName(DataTermKind kind) {
  switch (kind) {
    case DataTermKind::kTvFlux: return "tvflux";
    case DataTermKind::kSemantic: return "semantic";
    case DataTermKind::kTsdf: return "tsdf";
  }
  return "?";
}

DataTermKind ParseDataTermKind(std::string_view name) {
  for (DataTermKind k : {DataTermKind::kTvFlux, DataTermKind::kSemantic, DataTermKind::kTsdf})
    if (DataTermKindName(k) == name) return k;
  throw ValueError(fmt::format("data term '{}' is not one of tsdf, tvflux, semantic", name));
}

double DataTermOptions::BandM(double depth_m, double voxel_size_m) const {
  return std::max(band_voxels * voxel_size_m, band_sigmas * DepthSigmaM(depth_m));
}

double DataTermOptions::BandWeight(double band_m, double voxel_size_m) const {
  const double floor_m = band_voxels * voxel_size_m;
  // A band at its floor (every near pixel) needs no pow: the term's per-pixel hot path.
  return band_spread == 0 || band_m <= floor_m ? 1.0 : std::pow(floor_m / band_m, band_spread);
}

double DataTermOptions::ClassOffsetM(double depth_m, double voxel_size_m) const {
  return std::max(class_offset_voxels * voxel_size_m, class_offset_sigmas * DepthSigmaM(depth_m));
}

double DataTermOptions::LabelledClassDepthVoxels() const {
  return std::min(class_label_depth_voxels, class_depth_voxels);
}

double DataTermOptions::ClassPrecisionWeight(double depth_m, double voxel_size_m) const {
  return class_precision_weighting ? 1.0 / (1.0 + DepthSigmaM(depth_m) / voxel_size_m) : 1.0;
}

bool DataTermOptions::Check(std::string* why) const {
  auto fail = [&](std::string_view field, double value, std::string_view rule) {
    if (why) *why = fmt::format("DataTermOptions.{} = {} must be {}", field, value, rule);
    return false;
  };
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (!positive(band_voxels)) return fail("band_voxels", band_voxels, "> 0");
  if (!non_negative(depth_sigma_per_m2))
    return fail("depth_sigma_per_m2", depth_sigma_per_m2, ">= 0");
  if (!positive(band_sigmas)) return fail("band_sigmas", band_sigmas, "> 0");
  if (!(band_spread >= 0 && band_spread <= 1)) return fail("band_spread", band_spread, "in [0, 1]");
  if (!positive(beta)) return fail("beta", beta, "> 0");
  if (!non_negative(class_weight)) return fail("class_weight", class_weight, ">= 0");
  if (!positive(class_depth_voxels))
    return fail("class_depth_voxels", class_depth_voxels, "> 0");
  if (!positive(class_label_depth_voxels))
    return fail("class_label_depth_voxels", class_label_depth_voxels, "> 0");
  if (!non_negative(class_offset_voxels))
    return fail("class_offset_voxels", class_offset_voxels, ">= 0");
  if (!non_negative(class_offset_sigmas))
    return fail("class_offset_sigmas", class_offset_sigmas, ">= 0");
  if (!non_negative(sky_weight)) return fail("sky_weight", sky_weight, ">= 0");
  if (!non_negative(free_space_weight))
    return fail("free_space_weight", free_space_weight, ">= 0");
  if (free_space_weight >= beta)
    return fail("free_space_weight", free_space_weight, "smaller than beta");
  if (!(free_class_cost_mix >= 0 && free_class_cost_mix <= 1))
    return fail("free_class_cost_mix", free_class_cost_mix, "in [0, 1]");
  if (!(near_free_fraction >= 0 && near_free_fraction <= 1))
    return fail("near_free_fraction", near_free_fraction, "in [0, 1]");
  if (!(near_free_percentile >= 0 && near_free_percentile <= 100))
    return fail("near_free_percentile", near_free_percentile, "in [0, 100]");
  if (!non_negative(camera_free_radius_voxels))
    return fail("camera_free_radius_voxels", camera_free_radius_voxels, ">= 0");
  if (!positive(camera_free_weight))
    return fail("camera_free_weight", camera_free_weight, "> 0");
  if (!positive(class_cost_clamp)) return fail("class_cost_clamp", class_cost_clamp, "> 0");
  if (!positive(max_depth_m)) return fail("max_depth_m", max_depth_m, "> 0");
  if (!positive(evidence_budget_mib))
    return fail("evidence_budget_mib", evidence_budget_mib, "> 0");
  if (!positive(tsdf_truncation_voxels))
    return fail("tsdf_truncation_voxels", tsdf_truncation_voxels, "> 0");
  return true;
}

nlohmann::json DataTermOptions::ToJson() const {
  return {{"kind", DataTermKindName(kind)},
          {"band_voxels", band_voxels},
          {"depth_sigma_per_m2", depth_sigma_per_m2},
          {"band_sigmas", band_sigmas},
          {"beta", beta},
          {"class_weight", class_weight},
          {"class_depth_voxels", class_depth_voxels},
          {"class_label_depth_voxels", class_label_depth_voxels},
          {"class_offset_voxels", class_offset_voxels},
          {"class_offset_sigmas", class_offset_sigmas},
          {"class_precision_weighting", class_precision_weighting},
          {"band_spread", band_spread},
          {"sky_weight", sky_weight},
          {"free_space_weight", free_space_weight},
          {"free_class_cost_mix", free_class_cost_mix},
          {"near_free_fraction", near_free_fraction},
          {"near_free_percentile", near_free_percentile},
          {"camera_free_radius_voxels", camera_free_radius_voxels},
          {"camera_free_weight", camera_free_weight},
          {"class_cost_clamp", class_cost_clamp},
          {"max_depth_m", max_depth_m},
          {"use_confidence", use_confidence},
          {"evidence_budget_mib", evidence_budget_mib},
          {"tsdf_truncation_voxels", tsdf_truncation_voxels},
          {"tsdf_space_carving", tsdf_space_carving}};
}

}  // namespace semrec
