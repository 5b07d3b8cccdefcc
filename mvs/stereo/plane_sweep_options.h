// Options of the multi-view plane-sweep stereo (docs/stereo.md): window and
// plane counts, neighbour choice, depth range, sweep directions and filters.
//
//   PlaneSweepOptions o;
//   o.num_planes = 128;  o.num_neighbors = 5;  o.best_k = 3;
//   std::string why;
//   if (!o.Check(&why)) throw ValueError("stereo options: " + why);  // names field, value, rule
#pragma once

#include <string>

namespace semrec {

struct PlaneSweepOptions {
  // --- matching ---
  // Side of the square ZNCC window in pixels (odd, 3..31). 11 beat 7 on the
  // synthetic town (docs/benchmarks.md, "Plane-sweep stereo").
  int window_px = 11;
  // Planes per sweep direction (2..4096).
  int num_planes = 128;
  // Neighbour views matched against each reference view (1..32).
  int num_neighbors = 5;
  // Neighbour costs averaged per pixel and plane: the best K (1..num_neighbors);
  // neighbours that occlude or do not see the pixel drop out.
  int best_k = 3;
  // Reference windows whose grey-level standard deviation (intensities in
  // [0, 1]) is below this are textureless: no depth (>= 0).
  double min_texture_std = 0.004;

  // --- sweep directions ---
  // Planes parallel to the reference image plane, uniform in inverse depth.
  bool sweep_fronto_parallel = true;
  // Planes perpendicular to Dataset::up (ground and roofs; Gallup et al.),
  // uniform in height, when the dataset knows its up direction.
  bool sweep_ground = true;

  // --- depth range (per reference view) ---
  // Manual depth range in metres (world units times Dataset::scale_m_per_unit);
  // both 0 = automatic from the sparse points the view sees, else from the ROI.
  double min_depth_m = 0.0;
  double max_depth_m = 0.0;
  // Percentiles (fractions in [0, 1), low < high) of the visible sparse
  // points' depths that bound the automatic range.
  double depth_percentile_low = 0.02;
  double depth_percentile_high = 0.98;
  // Relative margin added beyond the percentiles: near / (1 + m), far * (1 + m) (>= 0).
  double depth_margin = 0.25;
  // Fewer visible sparse points than this: fall back to the ROI (>= 1).
  int min_sparse_points = 20;
  // Nearest depth as a share of the farthest when the ROI gives the range and
  // the camera is inside it ((0, 1)).
  double roi_near_fraction = 0.02;

  // --- neighbour choice (docs/stereo.md, "Neighbours") ---
  // Triangulation angle in degrees below which a shared point counts only in
  // proportion (short baselines give poor depth) (> 0).
  double min_triangulation_angle_deg = 4.0;
  // Shared points seen under a larger angle do not count (wide baselines
  // match poorly) (> min_triangulation_angle_deg, <= 180).
  double max_triangulation_angle_deg = 40.0;
  // Without sparse points: views whose optical axes differ more than this are
  // not neighbours (degrees, (0, 180]).
  double max_view_angle_deg = 60.0;

  // --- filters ---
  // Aggregated cost (1 - ZNCC, 0..2) above which a pixel gets no depth.
  double max_cost = 0.6;
  // Uniqueness 1 - best / second-best local minimum of the cost curve
  // (0..1): pixels below get no depth.
  double min_confidence = 0.05;
  // Multi-view geometric consistency (second pass of ComputeDepthMaps): a
  // depth survives when at least this many neighbours' depth maps agree with
  // it (0 = off, <= num_neighbors).
  int min_consistent_views = 1;
  // Relative depth difference (|z_neighbour - z_projected| / z_projected)
  // under which a neighbour agrees (> 0).
  double consistency_rel_depth = 0.01;
  // Connected regions of at most this many pixels (4-neighbours whose depths
  // differ by less than speckle_rel_depth) are removed (0 = off).
  int speckle_max_px = 100;
  // Relative depth step that separates speckle regions (> 0).
  double speckle_rel_depth = 0.02;

  // --- driver (ComputeDepthMaps) ---
  // Recompute views whose depth and confidence maps already exist.
  bool overwrite = false;

  // True when every field is in its domain; otherwise *why names the field,
  // its value and the rule.
  bool Check(std::string* why) const;
};

}  // namespace semrec
