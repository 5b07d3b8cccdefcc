// Multi-view plane-sweep stereo for one reference view (docs/stereo.md):
// fronto-parallel planes (uniform in inverse depth) and, when the up
// direction is known, ground-parallel planes (uniform in height); per plane
// every neighbour is warped by the plane's homography, cost = 1 - ZNCC over
// a window (box filters), the mean of the best K neighbour costs; winner take
// all per pixel over planes and directions with parabolic sub-plane
// interpolation; confidence = 1 - best / second-best local minimum; minimum
// confidence, maximum cost and speckle filters. Deterministic for any number
// of threads (fixed row strips in parallel).
//
//   std::vector<int> nbrs = SelectNeighbors(dataset, ref, options);
//   StereoResult r = ComputeDepthMap(dataset, ref, nbrs, options);  // loads, undistorts
//   float z = r.depth.at(x, y);            // z in world units, 0 = no depth
//   float c = r.confidence.at(x, y);       // 0..1
//   // In memory (pinhole cameras, grey images in [0, 1]):
//   StereoResult m = ComputeDepthMap(ref_view, neighbour_views, range, up, options);
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/camera/camera.h"
#include "engine/camera/rigid3d.h"
#include "engine/dataset/dataset.h"
#include "engine/image/image.h"
#include "mvs/stereo/plane_sweep_options.h"
#include "mvs/stereo/view_selection.h"

namespace semrec {

// One view as the sweep sees it.
struct StereoView {
  Camera camera;           // PINHOLE camera of `grey` (undistorted)
  Rigid3d cam_from_world;  // pose
  FloatImage grey;         // one channel, camera.width x camera.height, intensities in [0, 1]
};

struct StereoResult {
  FloatImage depth;       // "Z": z in world units, 0 = missing (docs/formats.md)
  FloatImage confidence;  // "confidence": uniqueness in [0, 1], 0 where depth is missing
  int num_valid_px = 0;   // pixels with depth
};

// The sweep on views in memory. `range` bounds the fronto-parallel sweep and,
// with range.has_ground and `up_world`, the ground sweep. Throws ValueError
// for a non-pinhole camera, an image of the wrong size or channel count, no
// neighbours, or options that fail Check().
StereoResult ComputeDepthMap(const StereoView& ref, const std::vector<StereoView>& neighbors,
                             const ViewDepthRange& range,
                             const std::optional<Eigen::Vector3d>& up_world,
                             const PlaneSweepOptions& options);

// The sweep for dataset view `ref_view` against views `neighbors` (indices
// into dataset.views): reads the images (grey, undistorted to the pinhole
// camera when the model has distortion), takes the depth range from
// ComputeViewDepthRange, and returns maps on the view's own (distorted) pixel
// grid. IoError for an unreadable image, ValueError for a size that
// disagrees with the camera (naming the file).
StereoResult ComputeDepthMap(const Dataset& dataset, int ref_view, const std::vector<int>& neighbors,
                             const PlaneSweepOptions& options);

}  // namespace semrec
