// Filters on depth maps (0 = missing): speckle removal and multi-view
// geometric consistency. Both clear depth and confidence together.
//
//   int removed = RemoveSpeckles(&r.depth, &r.confidence, 100, 0.02);
//   std::vector<DepthView> nbrs = {{&cam_b, pose_b, &depth_b}};
//   int dropped = FilterByConsistency(cam_a, pose_a, nbrs, 1, 0.01, &r.depth, &r.confidence);
#pragma once

#include <vector>

#include "engine/camera/camera.h"
#include "engine/camera/rigid3d.h"
#include "engine/image/image.h"

namespace semrec {

// Removes 4-connected regions of at most `max_region_px` pixels, where
// neighbouring pixels join a region when their depths differ by less than
// `rel_depth` times the smaller one. `confidence` may be null. Returns the
// number of pixels cleared. Deterministic (scan order).
int RemoveSpeckles(FloatImage* depth, FloatImage* confidence, int max_region_px, double rel_depth);

// A neighbour's depth map and the camera it lies on (any COLMAP model).
struct DepthView {
  const Camera* camera = nullptr;
  Rigid3d cam_from_world;
  const FloatImage* depth = nullptr;
};

// Keeps a depth of the reference map when at least `min_views` neighbours
// see its 3D point in front of them, inside their image, with a depth whose
// relative difference to the point's depth in that neighbour is at most
// `rel_depth` (nearest pixel). Clears the others (and their confidence, when
// not null); returns how many were cleared.
int FilterByConsistency(const Camera& camera, const Rigid3d& cam_from_world,
                        const std::vector<DepthView>& neighbors, int min_views, double rel_depth,
                        FloatImage* depth, FloatImage* confidence);

}  // namespace semrec
