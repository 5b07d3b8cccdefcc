// Discrete object shape priors (seed 002 Sec. V-A/B, docs/priors.md "Object
// shape priors"): per voxel of a reference volume, the half-space distances
// d_n = −log P(n) over a direction set S of the polytope Wulff shape
// W = {p : nᵀp ≤ d_n} of the transition object → free (n points out of the
// object), learned from meshes of one object class.
//
//   ObjectPriorOptions o;  o.object_label = "car";  o.voxel_size_m = 0.1;
//   std::string why;  if (!o.Check(&why)) throw ValueError(why);
//   ObjectPrior prior = TrainObjectPrior({{"beetle", mesh_a}, {"alt", mesh_b}}, o);
//   const float* d = prior.VoxelDistances({10, 5, 7});   // nullptr: default
//   int n = prior.MinCostDirection({10, 5, 7});          // argmin d_n
//   SaveObjectPrior("car_prior.vdb", prior);             // priors/object_prior_io.h
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/mesh/tri_mesh.h"
#include "engine/volume/grid_spec.h"
#include "priors/object_prior_directions.h"

namespace semrec {

struct ObjectPriorOptions {
  // Label the prior is for; the transition is object_label → free.
  std::string object_label = "car";
  // Icosahedron subdivision level of S (0..4: 12, 42, 162, 642, 2562 directions).
  int directions_level = 2;
  // Voxel edge of the prior volume, metres of the reference frame (> 0).
  double voxel_size_m = 0.1;
  // Normalisation (used when `alignments` is empty): the bounding box of each
  // mesh is centred at the origin, its `mesh_up_axis` becomes +z and it is
  // scaled uniformly so that its largest extent is reference_extent_m.
  double reference_extent_m = 4.0;
  // Axis of the mesh files that points up (0, 1, 2; OBJ files are usually y-up).
  int mesh_up_axis = 1;
  // Given alignments instead: one reference_from_mesh 4x4 affine per mesh
  // (last row 0 0 0 1, invertible), applied to the vertices as they are.
  std::vector<Eigen::Matrix4d> alignments;
  // Voxels around the union of the aligned meshes' bounding boxes (>= 1; at
  // least the spatial kernel radius + 1 is used).
  int margin_voxels = 2;
  // σ of the Gaussian (in angle) that spreads each bin over nearby directions,
  // degrees (0 = none; truncated at 3σ, mass preserving).
  double direction_smoothing_deg = 8.0;
  // σ of the separable Gaussian across voxels, voxels (0 = none; truncated at
  // ceil(3σ), mass preserving).
  double spatial_smoothing_voxels = 0.6;
  // ε: P(n) below it is raised to it, so d_n ≤ −log ε (the default distance
  // of voxels without training surface). In (0, 1).
  double probability_floor = 1e-3;
  // Multiplier of every distance (the weight of the prior against the data term; > 0).
  double cost_scale = 1.0;
  // Extra instances per mesh, stretched per axis (about the reference origin)
  // by factors drawn uniformly from [1 − s, 1 + s], s = deform_max_stretch.
  int deformed_instances = 0;
  double deform_max_stretch = 0.1;  // in [0, 0.5)
  std::uint64_t deform_seed = 1;
  // Names field, value and rule when false.
  bool Check(std::string* why) const;
};

struct ObjectPrior {
  DirectionSet directions;    // S
  GridSpec grid;              // prior volume in the reference frame (up_axis 2)
  std::string object_label;   // transition object_label → free
  float default_distance = 0; // every d_n of a voxel without training surface
  float probability_floor = 0;
  // Per voxel (GridSpec::LinearIndex) the slot of its distances, −1 = default.
  std::vector<std::int32_t> slot;
  // slot * directions.size() + n: d_n of that voxel, >= 0.
  std::vector<float> distances;
  // JSON texts kept in the file: how the meshes were aligned (mode, per-mesh
  // reference_from_mesh, instances) and the options used.
  std::string alignment_json = "{}";
  std::string training_json = "{}";

  int num_directions() const { return directions.size(); }
  std::int64_t num_trained_voxels() const;
  // Distances of voxel ijk, nullptr when it has none (default_distance) or is
  // outside the grid.
  const float* VoxelDistances(const Eigen::Vector3i& ijk) const;
  // argmin_n d_n of voxel ijk (lowest index on ties; 0 for default voxels).
  int MinCostDirection(const Eigen::Vector3i& ijk) const;
  // Sizes agree, slots valid and unique, distances finite and in
  // [0, default_distance], default_distance finite > 0.
  bool Check(std::string* why) const;
};

// One training mesh: a name for messages/metadata and its triangles.
struct ObjectTrainingMesh {
  std::string name;
  TriMesh mesh;
};

// The normalising reference_from_mesh alignment of the options for `mesh`.
// ValueError (naming `name`) for a mesh with no extent.
Eigen::Matrix4d NormalizingAlignment(const TriMesh& mesh, const std::string& name,
                                     const ObjectPriorOptions& options);

// Trains the prior. ValueError naming the mesh for an empty mesh, non-finite
// vertices, bad indices, zero total area or a bad alignment; ValueError for
// bad options. Deterministic.
ObjectPrior TrainObjectPrior(const std::vector<ObjectTrainingMesh>& meshes,
                             const ObjectPriorOptions& options);

}  // namespace semrec
