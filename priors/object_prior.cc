#include "priors/object_prior.h"

#include <cmath>
#include <set>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <fmt/format.h>

#include "engine/camera/up_axis.h"
#include "engine/core/errors.h"

namespace semrec {

bool ObjectPriorOptions::Check(std::string* why) const {
  auto fail = [&](std::string msg) {
    if (why) *why = "object prior options: " + std::move(msg);
    return false;
  };
  if (object_label.empty() || object_label == "free")
    return fail(fmt::format("object_label '{}' must name an occupied class (not empty, not 'free')",
                            object_label));
  if (directions_level < 0 || directions_level > DirectionSet::kMaxLevel)
    return fail(fmt::format("directions_level {} must be in 0..{}", directions_level,
                            DirectionSet::kMaxLevel));
  if (!(std::isfinite(voxel_size_m) && voxel_size_m > 0))
    return fail(fmt::format("voxel_size_m {} must be finite and > 0", voxel_size_m));
  if (!(std::isfinite(reference_extent_m) && reference_extent_m > 0))
    return fail(fmt::format("reference_extent_m {} must be finite and > 0", reference_extent_m));
  if (reference_extent_m / voxel_size_m > 2000)
    return fail(fmt::format("reference_extent_m / voxel_size_m = {} must be <= 2000 voxels",
                            reference_extent_m / voxel_size_m));
  if (mesh_up_axis < 0 || mesh_up_axis > 2)
    return fail(fmt::format("mesh_up_axis {} must be 0, 1 or 2", mesh_up_axis));
  for (size_t m = 0; m < alignments.size(); ++m) {
    const Eigen::Matrix4d& a = alignments[m];
    if (!a.allFinite()) return fail(fmt::format("alignments[{}] has a non-finite entry", m));
    if (a.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      return fail(fmt::format("alignments[{}] last row ({}, {}, {}, {}) must be 0 0 0 1", m,
                              a(3, 0), a(3, 1), a(3, 2), a(3, 3)));
    if (std::abs(a.topLeftCorner<3, 3>().determinant()) < 1e-12)
      return fail(fmt::format("alignments[{}] is singular (|det| < 1e-12)", m));
  }
  if (margin_voxels < 1 || margin_voxels > 100)
    return fail(fmt::format("margin_voxels {} must be in 1..100", margin_voxels));
  if (!(std::isfinite(direction_smoothing_deg) && direction_smoothing_deg >= 0 &&
        direction_smoothing_deg <= 90))
    return fail(fmt::format("direction_smoothing_deg {} must be in [0, 90]", direction_smoothing_deg));
  if (!(std::isfinite(spatial_smoothing_voxels) && spatial_smoothing_voxels >= 0 &&
        spatial_smoothing_voxels <= 5))
    return fail(fmt::format("spatial_smoothing_voxels {} must be in [0, 5]", spatial_smoothing_voxels));
  if (!(probability_floor > 0 && probability_floor < 1))
    return fail(fmt::format("probability_floor {} must be in (0, 1)", probability_floor));
  if (!(std::isfinite(cost_scale) && cost_scale > 0))
    return fail(fmt::format("cost_scale {} must be finite and > 0", cost_scale));
  if (deformed_instances < 0 || deformed_instances > 100)
    return fail(fmt::format("deformed_instances {} must be in 0..100", deformed_instances));
  if (!(deform_max_stretch >= 0 && deform_max_stretch < 0.5))
    return fail(fmt::format("deform_max_stretch {} must be in [0, 0.5)", deform_max_stretch));
  return true;
}

std::int64_t ObjectPrior::num_trained_voxels() const {
  return num_directions() ? static_cast<std::int64_t>(distances.size()) / num_directions() : 0;
}

const float* ObjectPrior::VoxelDistances(const Eigen::Vector3i& ijk) const {
  if (!grid.Contains(ijk)) return nullptr;
  const std::int32_t s = slot[static_cast<size_t>(grid.LinearIndex(ijk))];
  if (s < 0) return nullptr;
  return distances.data() + static_cast<size_t>(s) * static_cast<size_t>(num_directions());
}

int ObjectPrior::MinCostDirection(const Eigen::Vector3i& ijk) const {
  const float* d = VoxelDistances(ijk);
  if (!d) return 0;
  int best = 0;
  for (int n = 1; n < num_directions(); ++n)
    if (d[n] < d[best]) best = n;
  return best;
}

bool ObjectPrior::Check(std::string* why) const {
  auto fail = [&](std::string msg) {
    if (why) *why = "object prior: " + std::move(msg);
    return false;
  };
  std::string spec_why;
  if (!grid.Check(&spec_why)) return fail(spec_why);
  if (num_directions() < 12) return fail(fmt::format("{} directions, need >= 12", num_directions()));
  if (!(std::isfinite(default_distance) && default_distance > 0))
    return fail(fmt::format("default_distance {} must be finite and > 0", default_distance));
  if (static_cast<std::int64_t>(slot.size()) != grid.num_voxels())
    return fail(fmt::format("{} slots for {} voxels", slot.size(), grid.num_voxels()));
  if (distances.size() % static_cast<size_t>(num_directions()) != 0)
    return fail(fmt::format("{} distances is not a multiple of {} directions", distances.size(),
                            num_directions()));
  const std::int64_t trained = num_trained_voxels();
  std::vector<bool> used(static_cast<size_t>(trained), false);
  for (size_t v = 0; v < slot.size(); ++v) {
    const std::int32_t s = slot[v];
    if (s < -1 || s >= trained) return fail(fmt::format("voxel {} has slot {} of {}", v, s, trained));
    if (s < 0) continue;
    if (used[static_cast<size_t>(s)]) return fail(fmt::format("slot {} is used twice", s));
    used[static_cast<size_t>(s)] = true;
  }
  for (size_t i = 0; i < used.size(); ++i)
    if (!used[i]) return fail(fmt::format("slot {} belongs to no voxel", i));
  for (size_t i = 0; i < distances.size(); ++i)
    if (!(std::isfinite(distances[i]) && distances[i] >= 0 &&
          distances[i] <= default_distance * (1 + 1e-6f)))
      return fail(fmt::format("distance {} = {} must be finite and in [0, {}]", i, distances[i],
                              default_distance));
  return true;
}

Eigen::Matrix4d NormalizingAlignment(const TriMesh& mesh, const std::string& name,
                                     const ObjectPriorOptions& options) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  const double extent = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
  if (!(std::isfinite(extent) && extent > 0))
    throw ValueError(fmt::format("training mesh '{}': zero or non-finite extent ({})", name, extent));
  const Eigen::Matrix3d perm = ZUpFromAxis(options.mesh_up_axis);  // a rotation
  const double s = options.reference_extent_m / extent;
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = s * perm;
  m.topRightCorner<3, 1>() = -s * perm * box.center();
  return m;
}

}  // namespace semrec
