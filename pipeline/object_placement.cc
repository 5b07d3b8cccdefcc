#include "pipeline/object_placement.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "engine/camera/up_axis.h"
#include "engine/core/errors.h"
#include "priors/object_prior_io.h"
#include "priors/object_prior_lookup.h"

namespace semrec {

Eigen::Matrix4d ObjectPose::WorldFromReference(int up_axis) const {
  const Eigen::Matrix3d axes = ZUpFromAxis(up_axis).transpose();  // world from a z-up reference
  const double yaw = yaw_deg * 3.14159265358979323846 / 180.0;
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * axes * turn;
  m.topRightCorner<3, 1>() = center_m;
  return m;
}

std::string ObjectPose::ToString() const {
  return fmt::format("{},{},{},{},{}", center_m.x(), center_m.y(), center_m.z(), yaw_deg, scale);
}

ObjectPose ParseObjectPose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(x))
      throw ValueError(fmt::format("object pose '{}': '{}' is not a finite number", text, item));
    v.push_back(x);
  }
  if (v.size() != 4 && v.size() != 5)
    throw ValueError(fmt::format("object pose '{}' has {} numbers; give x,y,z,yaw_deg[,scale]", text,
                                 v.size()));
  ObjectPose pose;
  pose.center_m = Eigen::Vector3d(v[0], v[1], v[2]);
  pose.yaw_deg = v[3];
  if (v.size() == 5) pose.scale = v[4];
  if (!(pose.scale > 0))
    throw ValueError(fmt::format("object pose '{}': scale {} must be > 0", text, pose.scale));
  return pose;
}

ObjectPlacement ObjectPlacement::Load(const std::filesystem::path& prior_file, const ObjectPose& pose,
                                      double cost_scale) {
  if (!(cost_scale > 0 && std::isfinite(cost_scale)))
    throw ValueError(fmt::format("object prior cost scale {} must be > 0", cost_scale));
  ObjectPlacement p;
  p.prior_ = std::make_shared<const ObjectPrior>(LoadObjectPrior(prior_file));
  p.pose_ = pose;
  p.cost_scale_ = cost_scale;
  return p;
}

std::int64_t ObjectPlacement::AddTo(const GridSpec& spec, int label, const std::vector<int>& others,
                                    LabelingProblem* problem) const {
  const ObjectPriorLookup lookup(*prior_, pose_.WorldFromReference(spec.up_axis));
  for (int other : others) problem->SetPolytopeTransition(label, other, lookup.normals());
  const int m = lookup.num_directions();
  std::vector<double> d(m);
  std::vector<float> f(m);
  const BlockGrid& blocks = problem->blocks();
  // Two passes: count the voxels in the prior volume, reserve exactly, fill.
  std::vector<Eigen::Vector3i> inside;
  for (int b = 0; b < blocks.size(); ++b)
    for (int v = 0; v < kBlockVoxels; ++v) {
      if (!problem->active()[static_cast<size_t>(b) * kBlockVoxels + v]) continue;
      const Eigen::Vector3i ijk = kBlockDim * blocks.coord(b) + Eigen::Vector3i(v % 8, (v / 8) % 8, v / 64);
      if (lookup.InsideVolume(spec.VoxelCenter(ijk))) inside.push_back(ijk);
    }
  problem->ReserveVoxelPolytopes(static_cast<std::int64_t>(inside.size()));
  for (const Eigen::Vector3i& ijk : inside) {
    lookup.Distances(spec.VoxelCenter(ijk), d.data());
    for (int k = 0; k < m; ++k) f[k] = static_cast<float>(cost_scale_ * d[k]);
    problem->SetVoxelPolytope(ijk, f.data());
  }
  return static_cast<std::int64_t>(inside.size());
}

}  // namespace semrec
