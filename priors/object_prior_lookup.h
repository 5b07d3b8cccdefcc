// The per-voxel Wulff shape of an object prior placed in a scene: what the
// solver calls for the transition (object, free). The prior's reference frame
// is placed by world_from_reference (rotation · uniform scale + translation,
// the object pose); a world point is mapped into the reference grid and d_n is
// interpolated trilinearly between the 8 surrounding prior voxels (default
// distance for voxels without training surface and outside the grid). The
// half-space normals are R·n for every voxel, so the solver keeps one normal
// set and |S| distances per voxel.
//
//   ObjectPriorLookup lookup(prior, world_from_car);         // pose of the car
//   std::vector<double> d(lookup.num_directions());
//   bool near_surface = lookup.Distances(voxel_center_m, d.data());
//   Eigen::Vector3d q = ProjectOntoHalfSpaces(lookup.normals(), d.data(), dual);
//   // priors/object_prior_projection.h: ≈ 3 µs for 162 faces. Polytope()
//   // builds a HalfSpacePolytope (vertex enumeration, O(|S|³): tests only).
//   HalfSpacePolytope w = lookup.Polytope(voxel_center_m);   // object → free
//   // (free → object uses −W: project −p and negate.)
#pragma once

#include <vector>

#include <Eigen/Core>

#include "priors/object_prior.h"
#include "priors/polytope.h"

namespace semrec {

class ObjectPriorLookup {
 public:
  // Keeps a reference to `prior` (it must outlive the lookup). ValueError for
  // a non-finite pose, a last row other than 0 0 0 1 or a linear part that is
  // not a positive rotation times a uniform scale (within 1e-6).
  ObjectPriorLookup(const ObjectPrior& prior, const Eigen::Matrix4d& world_from_reference);

  int num_directions() const { return static_cast<int>(normals_.size()); }
  // World-frame unit half-space normals, the same for every position.
  const std::vector<Eigen::Vector3d>& normals() const { return normals_; }
  // d_n at `world_m` into out[0 .. num_directions); true when at least one of
  // the interpolated prior voxels has training surface.
  bool Distances(const Eigen::Vector3d& world_m, double* out) const;
  // True when `world_m` falls in a cell of the prior volume (else the solver
  // may fall back to its ordinary prior for the transition).
  bool InsideVolume(const Eigen::Vector3d& world_m) const;
  // The reference-frame point of a world point.
  Eigen::Vector3d ToReference(const Eigen::Vector3d& world_m) const;
  // W = {p : normals()[n]ᵀp ≤ d_n} at `world_m` (passes Check()).
  HalfSpacePolytope Polytope(const Eigen::Vector3d& world_m) const;

 private:
  const ObjectPrior& prior_;
  Eigen::Matrix3d reference_from_world_linear_;
  Eigen::Vector3d reference_from_world_shift_;
  std::vector<Eigen::Vector3d> normals_;
};

}  // namespace semrec
