// `semrec train-prior --object-meshes A.obj B.obj --out car_prior.vdb` as a
// library call: read the meshes (any format Assimp reads), train the discrete
// object prior (priors/object_prior.h) and write it (priors/object_prior_io.h).
//
//   ObjectPriorRunOptions o;
//   o.meshes = {"beetle.obj", "beetle-alt.obj"};  o.out = "car_prior.vdb";
//   o.prior.object_label = "car";
//   ObjectPrior p = RunTrainObjectPrior(o);       // writes o.out
//   fmt::print("{}", FormatObjectPriorSummary(p));
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/mesh/tri_mesh.h"
#include "priors/object_prior.h"

namespace semrec {

// All triangles of all meshes of the file, vertices as stored (no transform
// beyond Assimp's node transforms). IoError when the file is missing or
// Assimp cannot read it, FormatError when it holds no triangles or a
// non-finite vertex; both name the file.
TriMesh ReadObjectMesh(const std::filesystem::path& path);

// Per-mesh alignments from a JSON file: {"alignments": [M_1, M_2, ...]}, each
// M a 4x4 reference_from_mesh as 4 rows of 4 numbers. FormatError naming the
// file for bad JSON or shapes.
std::vector<Eigen::Matrix4d> ReadObjectAlignments(const std::filesystem::path& path);

struct ObjectPriorRunOptions {
  // Training meshes of one object class (>= 1).
  std::vector<std::filesystem::path> meshes;
  // Output .vdb file.
  std::filesystem::path out;
  // Optional alignments file (ReadObjectAlignments); replaces the normalisation.
  std::filesystem::path alignments;
  ObjectPriorOptions prior;
  bool Check(std::string* why) const;
};

// Throws IoError/FormatError naming a bad input file, ValueError naming a bad
// mesh or option.
ObjectPrior RunTrainObjectPrior(const ObjectPriorRunOptions& options);

// Grid, directions, trained voxels, cost range, per-mesh alignment.
std::string FormatObjectPriorSummary(const ObjectPrior& prior);

}  // namespace semrec
