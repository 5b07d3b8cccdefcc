// A one-camera scene for the data-term tests: a pinhole camera at the
// origin looking along +z, a depth map of a fronto-parallel plane, optional
// class scores, all written to a scratch folder.
#pragma once

#include <string>

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <vector>

#include "engine/dataset/dataset.h"
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"
#include "tests/support/test_support.h"

namespace semrec {

// One pinhole camera at the origin looking along +z (world = camera frame),
// seeing a fronto-parallel plane at depth `plane_z` everywhere.
struct PlaneScene {
  testing::ScratchDir dir;
  Dataset dataset;
  GridSpec spec;

  explicit PlaneScene(double plane_z, int width = 16, int height = 12) {
    dataset.labels = LabelSet::DefaultUrban();
    dataset.cameras[1] = Camera::Create(CameraModel::kPinhole, width, height,
                                        {8.0, 8.0, width / 2.0, height / 2.0});
    View view;
    view.image_id = 1;
    view.name = "v.png";
    view.camera_id = 1;
    view.depth_path = dir / "v.depth.exr";
    FloatImage depth(width, height, {"Z"}, static_cast<float>(plane_z));
    WriteDepthMap(view.depth_path, depth);
    dataset.views.push_back(view);
    spec.voxel_size_m = 0.1;
    spec.origin_m = {-0.45, -0.35, 0.05};  // voxel (i,j,k) centre z = 0.05 + 0.1 k
    spec.dims = {10, 8, 40};
  }
  // Scores: channels sky, ground, building, vegetation, clutter with `p` everywhere.
  void AddScores(const std::vector<float>& p, std::vector<std::string> names = {
                                                  "sky", "ground", "building", "vegetation",
                                                  "clutter"}) {
    const Camera& cam = dataset.cameras.at(1);
    FloatImage scores(cam.width, cam.height, names);
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x)
        for (size_t c = 0; c < p.size(); ++c) scores.at(x, y, static_cast<int>(c)) = p[c];
    dataset.views[0].scores_path = dir / "v.scores.exr";
    WriteExr(dataset.views[0].scores_path, scores);
  }
};

// A view of PlaneScene's camera turned by `yaw_rad` about y and moved by `t`,
// seeing its own fronto-parallel plane at `plane_z` (the scene need not be
// consistent for the accumulation to be checked).
inline void AddTurnedView(PlaneScene* scene, double yaw_rad, const Eigen::Vector3d& t, float plane_z) {
  View view = scene->dataset.views[0];
  const int k = static_cast<int>(scene->dataset.views.size());
  view.image_id = k + 1;
  view.name = fmt::format("v{}.png", k);
  view.cam_from_world =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitY())), t);
  view.depth_path = scene->dir / fmt::format("v{}.depth.exr", k);
  const Camera& cam = scene->dataset.cameras.at(1);
  FloatImage depth(cam.width, cam.height, {"Z"}, plane_z);
  depth.at(1, 1) = 0.0f;  // a hole: sky or nothing
  WriteDepthMap(view.depth_path, depth);
  scene->dataset.views.push_back(view);
}

}  // namespace semrec
