// Per reference view: which views to match it against and over which depths
// to sweep (docs/stereo.md, "Neighbours" and "Depth range").
//
//   std::vector<int> nbrs = SelectNeighbors(dataset, ref, options);   // best first
//   ViewDepthRange r = ComputeViewDepthRange(dataset, ref, options);
//   // sweep fronto-parallel planes over [r.min_depth, r.max_depth] and, when
//   // r.has_ground, planes r.min_height..r.max_height below the camera.
#pragma once

#include <string>
#include <vector>

#include "engine/dataset/dataset.h"
#include "mvs/stereo/plane_sweep_options.h"

namespace semrec {

struct NeighborScore {
  int view = -1;          // index into Dataset::views
  double score = 0.0;     // larger is better; 0 = not a neighbour
  int shared_points = 0;  // sparse points seen by both views (0 in the fallback)
};

// Scores every other view as a neighbour of `ref_view`, best first (ties by
// view index). With sparse points: score = sum over the points both views
// see of w(angle), w(a) = min(1, a / min_triangulation_angle_deg) for
// a <= max_triangulation_angle_deg, else 0, where a is the point's
// triangulation angle between the two camera centres. When the reference
// view shares no sparse point with any view: 75 samples of the reference
// frustum (5 x 5 pixels at 3 depths, log-spaced over its depth range) and
// score = sum over samples that the other camera sees (in front, inside its
// image) of w(angle), for views whose optical axes differ by at most
// max_view_angle_deg. Views with score 0 are left out.
std::vector<NeighborScore> ScoreNeighbors(const Dataset& dataset, int ref_view,
                                          const PlaneSweepOptions& options);

// The options.num_neighbors best views of ScoreNeighbors (fewer when fewer
// have a positive score).
std::vector<int> SelectNeighbors(const Dataset& dataset, int ref_view,
                                 const PlaneSweepOptions& options);

struct ViewDepthRange {
  double min_depth = 0.0;  // z in world units, > 0
  double max_depth = 0.0;  // > min_depth
  // Ground sweep: heights of the planes below the camera centre along
  // Dataset::up, world units (0 < min_height < max_height), when has_ground.
  bool has_ground = false;
  double min_height = 0.0;
  double max_height = 0.0;
  std::string source;  // "options", "sparse" or "roi": where the depth range came from
  bool used_roi = false;  // the depth range, or the heights of a ground sweep, came from the ROI's corners
};

// Depth range of a view: the options' manual range, else the depth
// percentiles of the sparse points the view sees widened by depth_margin
// (when at least min_sparse_points), else the depths of the ROI's corners
// (near clamped to roi_near_fraction * far). Ground heights come from the same
// points (or the ROI corners) when Dataset::up is known. Throws ValueError
// naming the view when there is no source or the ROI lies behind the camera.
ViewDepthRange ComputeViewDepthRange(const Dataset& dataset, int view,
                                     const PlaneSweepOptions& options);

// True when some view's depth range or ground heights come from the
// dataset's region of interest (views that see too few sparse points): its
// depth maps then change with the region. Also true when a view has no depth
// range at all (ComputeViewDepthRange throws), so that callers that key cached
// maps on this rerun the stereo, which then reports the view.
bool DepthRangesUseRoi(const Dataset& dataset, const PlaneSweepOptions& options);

}  // namespace semrec
