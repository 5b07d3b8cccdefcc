// A region of interest from depth maps, for datasets without sparse points
// (given calibrations such as Strecha's or Middlebury's): every
// `stride_px`-th pixel with depth of every view is back-projected, and the
// box spans the `percentile` .. 100 − `percentile` percentiles of those
// points per axis, grown by `margin` of its size on every side.
//
//   if (dataset.roi.isEmpty()) dataset.roi = RoiFromDepthMaps(dataset, 2.0, 0.1);
#pragma once

#include <Eigen/Geometry>

#include "engine/dataset/dataset.h"

namespace semrec {

// Views without a depth map are skipped. Returns an empty box when no pixel
// has depth. ValueError for percentile outside [0, 50), margin < 0 or stride < 1.
Eigen::AlignedBox3d RoiFromDepthMaps(const Dataset& dataset, double percentile, double margin, int stride_px = 8);

}  // namespace semrec
