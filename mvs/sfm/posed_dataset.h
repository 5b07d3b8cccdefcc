// From posed, undistorted photos to the semrec dataset folder that depth,
// scores and fusion read (engine/dataset/semrec_dataset.h):
//   <out>/dataset.json  sparse/  images/   (+ scene_frame.json: how up and roi were found)
// Cameras become PINHOLE (they must carry no distortion), the images are
// hard-linked (copied across file systems) into <out>/images so the folder is
// self-contained, or, when larger than `max_image_size_px`, downscaled there
// (area averaging; the camera scaled with them), and the world is put into
// the scene frame (scene_frame.h).
// dataset.json is written last, so its presence means the folder is complete.
//
//   Dataset posed = LoadDataset("ws/colmap/undistorted");          // or a given model
//   Dataset d = WritePosedDataset(posed, "ws/dataset", SceneFrameOptions{}, 1600);
#pragma once

#include <filesystem>

#include "engine/dataset/dataset.h"
#include "mvs/sfm/scene_frame.h"

namespace semrec {

// True when every camera of the dataset is free of lens distortion.
bool HasOnlyPinholeCameras(const Dataset& dataset);

// Writes the folder and returns it as ReadSemrecDataset reads it.
// `max_image_size_px` bounds the longer image side (0 = keep the size). Throws
// ValueError naming the camera when one has distortion or an image whose size
// differs from its camera, and IoError naming the image when a view's image is
// missing or unreadable.
Dataset WritePosedDataset(Dataset posed, const std::filesystem::path& out, const SceneFrameOptions& scene,
                          int max_image_size_px = 0);

}  // namespace semrec
