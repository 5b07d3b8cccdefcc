#include "mvs/stereo/plane_sweep_options.h"

#include <cmath>

#include <fmt/format.h>

namespace semrec {

bool PlaneSweepOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  auto finite = [](double v) { return std::isfinite(v); };
  if (window_px < 3 || window_px > 31 || window_px % 2 == 0)
    return fail(fmt::format("window_px = {} must be odd and in [3, 31]", window_px));
  if (num_planes < 2 || num_planes > 4096)
    return fail(fmt::format("num_planes = {} must be in [2, 4096]", num_planes));
  if (num_neighbors < 1 || num_neighbors > 32)
    return fail(fmt::format("num_neighbors = {} must be in [1, 32]", num_neighbors));
  if (best_k < 1 || best_k > num_neighbors)
    return fail(fmt::format("best_k = {} must be in [1, num_neighbors = {}]", best_k, num_neighbors));
  if (!finite(min_texture_std) || min_texture_std < 0)
    return fail(fmt::format("min_texture_std = {} must be finite and >= 0", min_texture_std));
  if (!sweep_fronto_parallel && !sweep_ground)
    return fail("sweep_fronto_parallel and sweep_ground are both false: enable at least one direction");
  if (!finite(min_depth_m) || !finite(max_depth_m) || min_depth_m < 0 || max_depth_m < 0)
    return fail(fmt::format("min_depth_m = {}, max_depth_m = {} must be finite and >= 0",
                            min_depth_m, max_depth_m));
  if ((min_depth_m > 0) != (max_depth_m > 0) || (max_depth_m > 0 && min_depth_m >= max_depth_m))
    return fail(fmt::format("min_depth_m = {}, max_depth_m = {}: give both with min < max, or "
                            "neither (0 = automatic)",
                            min_depth_m, max_depth_m));
  if (!(depth_percentile_low >= 0 && depth_percentile_low < depth_percentile_high &&
        depth_percentile_high <= 1))
    return fail(fmt::format("depth_percentile_low = {}, depth_percentile_high = {} must satisfy "
                            "0 <= low < high <= 1",
                            depth_percentile_low, depth_percentile_high));
  if (!finite(depth_margin) || depth_margin < 0)
    return fail(fmt::format("depth_margin = {} must be finite and >= 0", depth_margin));
  if (min_sparse_points < 1)
    return fail(fmt::format("min_sparse_points = {} must be >= 1", min_sparse_points));
  if (!(roi_near_fraction > 0 && roi_near_fraction < 1))
    return fail(fmt::format("roi_near_fraction = {} must be in (0, 1)", roi_near_fraction));
  if (!(min_triangulation_angle_deg > 0))
    return fail(fmt::format("min_triangulation_angle_deg = {} must be > 0",
                            min_triangulation_angle_deg));
  if (!(max_triangulation_angle_deg > min_triangulation_angle_deg &&
        max_triangulation_angle_deg <= 180))
    return fail(fmt::format("max_triangulation_angle_deg = {} must be in "
                            "(min_triangulation_angle_deg = {}, 180]",
                            max_triangulation_angle_deg, min_triangulation_angle_deg));
  if (!(max_view_angle_deg > 0 && max_view_angle_deg <= 180))
    return fail(fmt::format("max_view_angle_deg = {} must be in (0, 180]", max_view_angle_deg));
  if (!(max_cost > 0 && max_cost <= 2))
    return fail(fmt::format("max_cost = {} must be in (0, 2]", max_cost));
  if (!(min_confidence >= 0 && min_confidence < 1))
    return fail(fmt::format("min_confidence = {} must be in [0, 1)", min_confidence));
  if (min_consistent_views < 0 || min_consistent_views > num_neighbors)
    return fail(fmt::format("min_consistent_views = {} must be in [0, num_neighbors = {}]",
                            min_consistent_views, num_neighbors));
  if (!(consistency_rel_depth > 0 && consistency_rel_depth < 1))
    return fail(fmt::format("consistency_rel_depth = {} must be in (0, 1)", consistency_rel_depth));
  if (speckle_max_px < 0)
    return fail(fmt::format("speckle_max_px = {} must be >= 0", speckle_max_px));
  if (!(speckle_rel_depth > 0 && speckle_rel_depth < 1))
    return fail(fmt::format("speckle_rel_depth = {} must be in (0, 1)", speckle_rel_depth));
  return true;
}

}  // namespace semrec
