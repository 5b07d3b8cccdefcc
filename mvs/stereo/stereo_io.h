// Images in and maps out of the sweep for dataset views: grey float images
// undistorted to the pinhole camera, and maps resampled back to the view's
// own camera.
//
//   StereoView v = LoadStereoView(dataset, i);     // pinhole camera, grey [0, 1]
//   FloatImage d = ResampleToCamera(depth_pinhole, dataset.CameraOf(dataset.views[i]));
#pragma once

#include "engine/camera/camera.h"
#include "engine/dataset/dataset.h"
#include "engine/image/image.h"
#include "mvs/stereo/plane_sweep.h"

namespace semrec {

// Reads view `index`'s image as grey in [0, 1] (cv::imread). When its camera
// has distortion the image is resampled (bilinear) onto camera.PinholeCamera().
// IoError when the image path is empty or unreadable; ValueError naming the
// file when its size disagrees with the camera.
StereoView LoadStereoView(const Dataset& dataset, int index);

// A map computed on `camera.PinholeCamera()` resampled (nearest pixel, so
// that depths are never blended across edges) onto `camera`'s pixel grid.
// Returns the map unchanged when the camera has no distortion.
FloatImage ResampleToCamera(const FloatImage& pinhole_map, const Camera& camera);

}  // namespace semrec
