// An object shape prior (priors/object_prior.h) placed in a reconstruction:
// `semrec reconstruct --object-prior car_prior.vdb --object-label car
// --object-pose x,y,z,yaw_deg[,scale]`. The pose puts the prior's reference
// frame (for normalised training meshes: the bounding-box centre, +z up,
// length along x) at (x, y, z) in the dataset's frame, turned by yaw about
// the dataset's up axis and scaled uniformly. Every problem voxel whose
// centre falls in the prior volume gets the polytope Wulff shape of the
// transitions from the object to every other label (or to those of
// --object-transitions, e.g. free: the one it was trained on;
// LabelingProblem::SetPolytopeTransition); the other voxels keep the prior
// file's shape for those pairs.
//
//   ObjectPlacement place = ObjectPlacement::Load("car_prior.vdb", ParseObjectPose("0,0,0.68,90"));
//   std::int64_t n = place.AddTo(spec, label_of_car, {0}, &problem);   // voxels with a polytope
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/volume/grid_spec.h"
#include "priors/object_prior.h"
#include "solvers/labeling_problem.h"

namespace semrec {

struct ObjectPose {
  // Where the reference origin goes, metres of the dataset frame.
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  // Turn about the dataset's up axis, degrees (counter-clockwise seen from above).
  double yaw_deg = 0.0;
  // Uniform scale of the reference frame (> 0).
  double scale = 1.0;
  // world_from_reference for a grid whose up axis is `up_axis`: reference
  // (x, y, z) → world (e_{a+1}, e_{a+2}, e_a) for a = up_axis (z-up: identity).
  Eigen::Matrix4d WorldFromReference(int up_axis) const;
  std::string ToString() const;  // "x,y,z,yaw,scale"
};

// "x,y,z,yaw_deg" or "x,y,z,yaw_deg,scale". ValueError naming the text and
// the bad value (not a number, not finite, scale <= 0).
ObjectPose ParseObjectPose(const std::string& text);

class ObjectPlacement {
 public:
  // Reads the prior (IoError / FormatError naming the file).
  static ObjectPlacement Load(const std::filesystem::path& prior_file, const ObjectPose& pose,
                              double cost_scale = 1.0);
  const ObjectPrior& prior() const { return *prior_; }
  const ObjectPose& pose() const { return pose_; }
  void set_pose(const ObjectPose& pose) { pose_ = pose; }
  // Sets the polytopes of the transitions `label` → each of `others` (free
  // space, label 0, and maybe ground) in every active voxel of `problem` (laid
  // out by `spec`) that lies in the prior volume, distances × cost_scale.
  // Returns how many voxels got one.
  std::int64_t AddTo(const GridSpec& spec, int label, const std::vector<int>& others,
                     LabelingProblem* problem) const;

 private:
  std::shared_ptr<const ObjectPrior> prior_;
  ObjectPose pose_;
  double cost_scale_ = 1.0;
};

}  // namespace semrec
