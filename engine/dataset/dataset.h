// A posed image collection in memory: intrinsic cameras, views (image,
// camera, pose cam_from_world, optional per-view maps), the label set, a
// region of interest and COLMAP's sparse points. Every reader in
// engine/dataset fills one; LoadDataset (load_dataset.h) picks the reader.
//
//   Dataset d = LoadDataset("/data/camvid_0016E5/colmap_sparse");
//   for (const View& v : d.views) {
//     const Camera& cam = d.CameraOf(v);
//     Eigen::Vector2d px = cam.Project(v.cam_from_world * x_world);
//     if (!v.depth_path.empty()) { /* a depth map exists for this view */ }
//   }
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/camera/camera.h"
#include "engine/camera/rigid3d.h"
#include "engine/core/label_set.h"

namespace semrec {

// COLMAP's "no 3D point" id (written as -1 in text, UINT64_MAX in binary).
inline constexpr std::uint64_t kInvalidPoint3DId = std::numeric_limits<std::uint64_t>::max();

// One keypoint of a view, as COLMAP stores it (kept for faithful round trips).
struct Point2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // pixel, COLMAP convention
  std::uint64_t point3d_id = kInvalidPoint3DId;
  bool operator==(const Point2D& other) const = default;
};

struct View {
  std::uint32_t image_id = 0;        // COLMAP IMAGE_ID, unique in the dataset
  std::string name;                  // image file name relative to Dataset::image_dir
  std::filesystem::path image_path;  // the image file; empty when the image folder is unknown
  std::uint32_t camera_id = 0;       // key into Dataset::cameras
  Rigid3d cam_from_world;            // world point -> camera frame
  // Per-view maps; an empty path means the map does not exist.
  std::filesystem::path depth_path;       // depth (z) map
  std::filesystem::path confidence_path;  // depth confidence map
  std::filesystem::path scores_path;      // per-class score map
  std::filesystem::path labels_path;      // label image
  std::vector<Point2D> points2d;          // COLMAP keypoints (empty for other sources)
};

struct TrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2d_idx = 0;
  bool operator==(const TrackElement& other) const = default;
};

// A COLMAP sparse 3D point.
struct SparsePoint {
  std::uint64_t id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Rgb rgb{0, 0, 0};
  double error_px = 0.0;  // mean reprojection error (COLMAP: -1 when not computed)
  std::vector<TrackElement> track;
  bool operator==(const SparsePoint& other) const = default;
};

struct Dataset {
  std::map<std::uint32_t, Camera> cameras;  // by COLMAP CAMERA_ID
  std::vector<View> views;                  // in file order
  std::vector<SparsePoint> points;          // in file order
  LabelSet labels = LabelSet::DefaultUrban();
  Eigen::AlignedBox3d roi;                      // region of interest; isEmpty() = unknown
  std::optional<Eigen::Vector3d> up;            // world "up" unit vector, when known
  double scale_m_per_unit = 1.0;                // metres per world unit (1 when unknown)
  // Whether scale_m_per_unit is known rather than the default: exact cameras
  // in metres (Strecha, Middlebury), a synthetic scene, or a scale set from
  // the scene (mvs/sfm/scene_frame.h). SfM poses alone have no scale.
  bool scale_known = false;
  std::filesystem::path image_dir;              // folder View::name is relative to; may be empty
  std::filesystem::path source;                 // the path it was read from
  std::string source_format;                    // "colmap-text", "middlebury", ... (for info)

  // The camera of a view; throws ValueError when its camera id is missing.
  const Camera& CameraOf(const View& view) const;
  // Index of the view with this name, or -1.
  int FindView(const std::string& name) const;
  // Cross-references: every view's camera exists and is valid, image ids are
  // unique, tracks name existing views and keypoints. False with *why set.
  bool Check(std::string* why) const;
};

}  // namespace semrec
