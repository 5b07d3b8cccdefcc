#include "priors/object_prior_lookup.h"

#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {

ObjectPriorLookup::ObjectPriorLookup(const ObjectPrior& prior,
                                     const Eigen::Matrix4d& world_from_reference)
    : prior_(prior) {
  const Eigen::Matrix4d& m = world_from_reference;
  if (!m.allFinite()) throw ValueError("object prior pose: non-finite entry");
  if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw ValueError(fmt::format("object prior pose: last row ({}, {}, {}, {}) must be 0 0 0 1",
                                 m(3, 0), m(3, 1), m(3, 2), m(3, 3)));
  const Eigen::Matrix3d a = m.topLeftCorner<3, 3>();
  const double det = a.determinant();
  if (!(det > 0)) throw ValueError(fmt::format("object prior pose: det {} must be > 0", det));
  const double s = std::cbrt(det);
  const Eigen::Matrix3d r = a / s;
  const double err = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (err > 1e-6)
    throw ValueError(fmt::format("object prior pose: the linear part is not a rotation times a "
                                 "uniform scale (|RᵀR − I| = {:.3g})", err));
  reference_from_world_linear_ = r.transpose() / s;
  reference_from_world_shift_ = -reference_from_world_linear_ * m.topRightCorner<3, 1>();
  // Normals of a similarity turn with R (a uniform scale keeps directions).
  for (const auto& n : prior.directions.directions()) normals_.push_back((r * n).normalized());
}

Eigen::Vector3d ObjectPriorLookup::ToReference(const Eigen::Vector3d& world_m) const {
  return reference_from_world_linear_ * world_m + reference_from_world_shift_;
}

bool ObjectPriorLookup::InsideVolume(const Eigen::Vector3d& world_m) const {
  const Eigen::Vector3d c = prior_.grid.WorldToIndex(ToReference(world_m));
  if (!c.allFinite() || c.cwiseAbs().maxCoeff() > 1e9) return false;
  return prior_.grid.Contains(c.array().round().cast<int>().matrix());
}

bool ObjectPriorLookup::Distances(const Eigen::Vector3d& world_m, double* out) const {
  const int nd = num_directions();
  const Eigen::Vector3d c = prior_.grid.WorldToIndex(ToReference(world_m));
  for (int n = 0; n < nd; ++n) out[n] = 0.0;
  if (!c.allFinite() || c.cwiseAbs().maxCoeff() > 1e9) {  // far outside: no int overflow
    for (int n = 0; n < nd; ++n) out[n] = prior_.default_distance;
    return false;
  }
  const Eigen::Vector3d f = c.array().floor();
  const Eigen::Vector3d t = c - f;
  const Eigen::Vector3i base = f.cast<int>();
  bool any = false;
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3i ijk = base;
    double w = 1;
    for (int k = 0; k < 3; ++k) {
      const int bit = (corner >> k) & 1;
      ijk[k] += bit;
      w *= bit ? t[k] : 1 - t[k];
    }
    if (w == 0) continue;
    const float* d = prior_.VoxelDistances(ijk);
    if (d) any = true;
    for (int n = 0; n < nd; ++n) out[n] += w * (d ? d[n] : prior_.default_distance);
  }
  return any;
}

HalfSpacePolytope ObjectPriorLookup::Polytope(const Eigen::Vector3d& world_m) const {
  std::vector<double> d(static_cast<size_t>(num_directions()));
  Distances(world_m, d.data());
  return HalfSpacePolytope(normals_, std::move(d));
}

}  // namespace semrec
