// Bad plane-sweep options are rejected with a message naming the field.
#include "mvs/stereo/plane_sweep_options.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace semrec {
namespace {

TEST(PlaneSweepOptions, DefaultsPass) {
  std::string why;
  EXPECT_TRUE(PlaneSweepOptions{}.Check(&why)) << why;
}

TEST(PlaneSweepOptions, BadValuesNameTheField) {
  const std::vector<std::pair<std::string, std::function<void(PlaneSweepOptions&)>>> cases = {
      {"window_px", [](PlaneSweepOptions& o) { o.window_px = 6; }},
      {"window_px", [](PlaneSweepOptions& o) { o.window_px = 1; }},
      {"num_planes", [](PlaneSweepOptions& o) { o.num_planes = 1; }},
      {"num_neighbors", [](PlaneSweepOptions& o) { o.num_neighbors = 0; }},
      {"best_k", [](PlaneSweepOptions& o) { o.best_k = 6; }},
      {"min_texture_std", [](PlaneSweepOptions& o) { o.min_texture_std = -1; }},
      {"sweep_fronto_parallel", [](PlaneSweepOptions& o) { o.sweep_fronto_parallel = o.sweep_ground = false; }},
      {"min_depth_m", [](PlaneSweepOptions& o) { o.min_depth_m = 5; }},
      {"max_depth_m", [](PlaneSweepOptions& o) { o.min_depth_m = 5; o.max_depth_m = 2; }},
      {"max_depth_m", [](PlaneSweepOptions& o) { o.max_depth_m = std::nan(""); }},
      {"depth_percentile_low", [](PlaneSweepOptions& o) { o.depth_percentile_low = 0.9; o.depth_percentile_high = 0.5; }},
      {"depth_margin", [](PlaneSweepOptions& o) { o.depth_margin = -0.1; }},
      {"min_sparse_points", [](PlaneSweepOptions& o) { o.min_sparse_points = 0; }},
      {"roi_near_fraction", [](PlaneSweepOptions& o) { o.roi_near_fraction = 1; }},
      {"min_triangulation_angle_deg", [](PlaneSweepOptions& o) { o.min_triangulation_angle_deg = 0; }},
      {"max_triangulation_angle_deg", [](PlaneSweepOptions& o) { o.max_triangulation_angle_deg = 2; }},
      {"max_view_angle_deg", [](PlaneSweepOptions& o) { o.max_view_angle_deg = 0; }},
      {"max_cost", [](PlaneSweepOptions& o) { o.max_cost = 3; }},
      {"min_confidence", [](PlaneSweepOptions& o) { o.min_confidence = 1; }},
      {"min_consistent_views", [](PlaneSweepOptions& o) { o.min_consistent_views = 9; }},
      {"consistency_rel_depth", [](PlaneSweepOptions& o) { o.consistency_rel_depth = 0; }},
      {"speckle_max_px", [](PlaneSweepOptions& o) { o.speckle_max_px = -1; }},
      {"speckle_rel_depth", [](PlaneSweepOptions& o) { o.speckle_rel_depth = 0; }},
  };
  for (const auto& [field, change] : cases) {
    PlaneSweepOptions o;
    change(o);
    std::string why;
    EXPECT_FALSE(o.Check(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << field << ": " << why;
  }
}

}  // namespace
}  // namespace semrec
