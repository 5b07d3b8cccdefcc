// A summary of a dataset for `semrec info`: views, cameras, which per-view
// maps exist, the extent of the sparse points and the label set.
//
//   DatasetSummary s = DescribeDataset(LoadDataset(path));
//   fmt::print("{}", s.ToText());
//   WriteTextFileAtomically("info.json", s.ToJson().dump(2));
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>

#include "engine/dataset/dataset.h"

namespace semrec {

// Cameras sharing a model and image size.
struct CameraGroup {
  CameraModel model = CameraModel::kPinhole;
  int width = 0;
  int height = 0;
  size_t num_cameras = 0;
  size_t num_views = 0;  // views using one of these cameras
};

struct DatasetSummary {
  std::string source;         // the path read
  std::string source_format;  // Dataset::source_format
  size_t num_views = 0;
  size_t num_cameras = 0;
  std::vector<CameraGroup> camera_groups;  // sorted by model id, then size
  // Views whose file exists (an empty path counts as missing).
  size_t num_images = 0;
  size_t num_depth_maps = 0;
  size_t num_confidence_maps = 0;
  size_t num_score_maps = 0;
  size_t num_label_maps = 0;
  size_t num_points = 0;
  std::optional<Eigen::AlignedBox3d> points_box;         // all sparse points
  std::optional<Eigen::AlignedBox3d> points_box_robust;  // 1st..99th percentile per axis
  std::optional<Eigen::AlignedBox3d> camera_centres_box;
  std::vector<std::string> label_names;
  std::optional<Eigen::AlignedBox3d> roi;
  std::optional<Eigen::Vector3d> up;
  double scale_m_per_unit = 1.0;
  bool scale_known = false;  // Dataset::scale_known

  // Multi-line human-readable report.
  std::string ToText() const;
  nlohmann::json ToJson() const;
};

// Checks file existence for the maps but reads none of them.
DatasetSummary DescribeDataset(const Dataset& dataset);

// The box spanning the `lo`..`hi` quantiles (0..1) of each coordinate, with
// COLMAP's index rule floor(q (n - 1)); nullopt for no points.
std::optional<Eigen::AlignedBox3d> QuantileBox(const std::vector<Eigen::Vector3d>& points, double lo,
                                               double hi);

}  // namespace semrec
