#include "priors/object_prior_mesh.h"

#include <algorithm>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "priors/object_prior_io.h"

namespace semrec {

TriMesh ReadObjectMesh(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "mesh file does not exist");
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(path.string(), aiProcess_Triangulate |
                                                           aiProcess_JoinIdenticalVertices |
                                                           aiProcess_PreTransformVertices);
  if (!ai || !ai->mRootNode)
    throw IoError(path, fmt::format("Assimp cannot read it: {}", importer.GetErrorString()));
  TriMesh mesh;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* am = ai->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v) {
      const aiVector3D& p = am->mVertices[v];
      mesh.vertices.emplace_back(p.x, p.y, p.z);
      if (!mesh.vertices.back().allFinite())
        throw FormatError(path, fmt::format("vertex {} of mesh {} is not finite ({}, {}, {})", v, m,
                                            p.x, p.y, p.z));
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no normal
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) throw FormatError(path, "the file holds no triangles");
  std::string why;
  if (!mesh.Check(&why)) throw FormatError(path, why);
  return mesh;
}

std::vector<Eigen::Matrix4d> ReadObjectAlignments(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, fmt::format("not valid JSON: {}", e.what()));
  }
  if (!j.is_object() || !j.contains("alignments") || !j["alignments"].is_array())
    throw FormatError(path, "expected {\"alignments\": [4x4 matrices]}");
  std::vector<Eigen::Matrix4d> out;
  for (size_t k = 0; k < j["alignments"].size(); ++k) {
    const auto& m = j["alignments"][k];
    Eigen::Matrix4d a;
    if (!m.is_array() || m.size() != 4)
      throw FormatError(path, fmt::format("alignments[{}] must be 4 rows", k));
    for (int r = 0; r < 4; ++r) {
      if (!m[r].is_array() || m[r].size() != 4)
        throw FormatError(path, fmt::format("alignments[{}] row {} must hold 4 numbers", k, r));
      for (int c = 0; c < 4; ++c) {
        if (!m[r][c].is_number())
          throw FormatError(path, fmt::format("alignments[{}][{}][{}] is not a number", k, r, c));
        a(r, c) = m[r][c].get<double>();
      }
    }
    out.push_back(a);
  }
  return out;
}

bool ObjectPriorRunOptions::Check(std::string* why) const {
  if (meshes.empty()) {
    if (why) *why = "object prior: meshes is empty; give at least one training mesh";
    return false;
  }
  if (out.empty()) {
    if (why) *why = "object prior: out is empty; give the output .vdb file";
    return false;
  }
  return prior.Check(why);
}

ObjectPrior RunTrainObjectPrior(const ObjectPriorRunOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  ObjectPriorOptions o = options.prior;
  if (!options.alignments.empty()) o.alignments = ReadObjectAlignments(options.alignments);
  std::vector<ObjectTrainingMesh> meshes;
  for (const auto& p : options.meshes) meshes.push_back({p.string(), ReadObjectMesh(p)});
  ObjectPrior prior = TrainObjectPrior(meshes, o);
  SaveObjectPrior(options.out, prior);
  return prior;
}

std::string FormatObjectPriorSummary(const ObjectPrior& prior) {
  const GridSpec& g = prior.grid;
  float lo = prior.default_distance;
  for (float d : prior.distances) lo = std::min(lo, d);
  std::string s = fmt::format(
      "object prior '{}' -> free: {} directions (icosahedron level {}), grid {}x{}x{} voxels of "
      "{} m (reference frame, z up), origin ({:.3f}, {:.3f}, {:.3f})\n",
      prior.object_label, prior.num_directions(), prior.directions.level(), g.dims.x(), g.dims.y(),
      g.dims.z(), g.voxel_size_m, g.origin_m.x(), g.origin_m.y(), g.origin_m.z());
  s += fmt::format("  {} of {} voxels trained; d_n in [{:.3f}, {:.3f}], default {:.3f} (floor {})\n",
                   prior.num_trained_voxels(), g.num_voxels(), lo, prior.default_distance,
                   prior.default_distance, prior.probability_floor);
  const auto align = nlohmann::json::parse(prior.alignment_json, nullptr, false);
  if (align.is_object() && align.contains("meshes"))
    for (const auto& m : align["meshes"])
      s += fmt::format("  mesh {} ({} alignment, {} deformed copies)\n",
                       m.value("name", std::string("?")), align.value("mode", std::string("?")),
                       m.contains("stretches") ? m["stretches"].size() : 0);
  return s;
}

}  // namespace semrec
