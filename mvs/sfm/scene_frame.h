// The frame a reconstruction is solved in: "up" along +z and a region of
// interest, estimated from the cameras and the sparse points of a posed
// dataset (SfM output has arbitrary orientation and scale).
//
// Up direction: first the mean of the cameras' up axes (−y of each camera in
// the world: photographers hold cameras roughly level). Then RANSAC looks for
// the dominant plane of the sparse points among planes whose normal lies
// within `ground_max_tilt_deg` of that camera up; when such a plane holds at
// least `min_ground_support` of the points, its least-squares normal (oriented
// towards the cameras) is the up direction: ground is levelled more precisely
// than cameras are held. Otherwise the camera mean is kept.
// Region of interest, in the aligned frame: the whole extent of the sparse
// points that at least `roi_min_views` views see (short tracks are where SfM's
// outliers are; long ones reach the far end of a street and the tops of its
// facades, which percentiles cut away), kept within `roi_max_reach` median
// observation distances of the cameras (far hills seen by every view do not
// stretch the grid), its floor the `roi_percentile` percentile of their
// heights when a ground plane was found (below it, points are reflections and
// mismatches); without tracks, or with fewer than 20 such points, the
// `roi_percentile` and 100 − `roi_percentile` percentiles of all points per
// axis. Then grown by `roi_margin` of the box size on every side (and down to
// below the ground plane when one was found).
//
//   SceneFrame frame = EstimateSceneFrame(dataset, SceneFrameOptions{});
//   ApplySceneFrame(frame, &dataset);   // poses and points rotated: up = +z, roi set
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "engine/camera/rigid3d.h"
#include "engine/dataset/dataset.h"

namespace semrec {

// The version of the region rule below; raised whenever RegionOfInterest
// gives other boxes for the same options, so that a photo workspace computes
// its region again (1: percentiles of all points; 2: the points' tracks).
inline constexpr int kRegionRuleVersion = 2;

struct SceneFrameOptions {
  // Up direction in the input world frame; set = skip the estimate.
  std::optional<Eigen::Vector3d> up;
  // Rotate (and shift) the world so that up is +z and the ground (or the
  // points' median) sits at the origin; false = keep the input frame.
  bool align_up = true;
  // Ground candidates: planes whose normal is within this angle of the
  // cameras' mean up (degrees, in (0, 90)).
  double ground_max_tilt_deg = 30.0;
  // RANSAC inlier distance, as a share of the points' robust extent (> 0).
  double ground_inlier_share = 0.01;
  // Share of the points the ground plane must hold to be used (in (0, 1]).
  double min_ground_support = 0.1;
  // RANSAC hypotheses (>= 1); the sampling is seeded, so results repeat.
  int ransac_iterations = 1000;
  // Region of interest in the aligned frame, overriding the estimate (empty = estimate).
  Eigen::AlignedBox3d roi;
  // Points seen by at least this many views bound the ROI by their whole
  // extent (>= 0; 0 = off: the percentiles below, of all points).
  int roi_min_views = 5;
  // Those points count within this many median observation distances (a
  // camera to a point it sees) of the cameras' bounding box (> 0).
  double roi_max_reach = 10.0;
  // Lower percentile of the points per axis bounding the ROI when the rule
  // above does not apply (in [0, 50)); also the depth maps' percentile where
  // they give the region.
  double roi_percentile = 2.0;
  // Margin added on every side, as a share of the box size per axis (>= 0).
  double roi_margin = 0.1;
  // Metres per world unit when known (> 0); 0 = from camera_height_m or unknown (1).
  double scale_m_per_unit = 0.0;
  // Height of the cameras above the ground in metres (e.g. 1.5 for a car
  // camera); with a ground plane it sets scale_m_per_unit. 0 = unused.
  double camera_height_m = 0.0;

  bool Check(std::string* why) const;
};

struct SceneFrame {
  Eigen::Vector3d up_input = Eigen::Vector3d::UnitZ();  // up in the input frame (unit)
  Eigen::Vector3d camera_up_input = Eigen::Vector3d::UnitZ();  // the cameras' mean up (unit)
  std::string up_method;  // "given", "ground-plane", "camera-axes"
  // Ground plane n·x + d = 0 in the input frame (n = up_input) when found.
  std::optional<Eigen::Vector4d> ground_input;
  double ground_support = 0.0;  // share of points on the ground plane
  Rigid3d aligned_from_input;   // identity unless align_up
  Eigen::AlignedBox3d roi;      // in the aligned frame
  double scale_m_per_unit = 1.0;
  bool scale_known = false;  // from the options, the camera height, or the input dataset

  nlohmann::json ToJson() const;
};

// The region of interest of points already in the aligned frame: options.roi
// when given, else the per-axis percentiles grown by the margin, and down to
// z = −margin when `ground_at_origin` (a ground plane was found and aligned to
// z = 0). Empty when nothing is given and there are no points.
Eigen::AlignedBox3d RegionOfInterest(const std::vector<Eigen::Vector3d>& aligned_points,
                                     const SceneFrameOptions& options, bool ground_at_origin);

// The region of a dataset's sparse points and views (in its own frame; the
// box in the frame of `aligned_from_input`): the rule of the header comment,
// then the margins of the overload above.
Eigen::AlignedBox3d RegionOfInterest(const Dataset& dataset, const Rigid3d& aligned_from_input,
                                     const SceneFrameOptions& options, bool ground_at_origin);

// Throws ValueError when the options fail Check() or the dataset has no view.
// Without sparse points the up comes from the cameras and the ROI stays empty
// unless given.
SceneFrame EstimateSceneFrame(const Dataset& dataset, const SceneFrameOptions& options);

// Moves poses and points into the aligned frame and sets up (+z when
// aligned), roi and scale_m_per_unit.
void ApplySceneFrame(const SceneFrame& frame, Dataset* dataset);

// The `aligned_from_input` transform of a scene_frame.json written with
// SceneFrame::ToJson (a photo workspace's dataset/scene_frame.json): maps the
// input poses' world into the workspace's z-up frame. Throws IoError /
// FormatError naming the file and the key.
Rigid3d ReadAlignedFromInput(const std::filesystem::path& path);

// The whole frame back from a scene_frame.json (the reader of ToJson's
// format, docs/formats.md); throws IoError / FormatError naming the file and
// the key that is missing or malformed. Files without `scale_known` (written
// before it existed) read it as scale_m_per_unit ≠ 1, the rule of that time.
SceneFrame ReadSceneFrame(const std::filesystem::path& path);

// Writes frame.ToJson() to `path` atomically (temp file, then rename).
void WriteSceneFrame(const SceneFrame& frame, const std::filesystem::path& path);

}  // namespace semrec
