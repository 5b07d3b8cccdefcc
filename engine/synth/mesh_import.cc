#include "engine/synth/mesh_import.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include "engine/camera/up_axis.h"
#include "engine/core/errors.h"
#include "engine/mesh/ply_io.h"
#include "engine/synth/town.h"

namespace semrec {

bool MeshSceneOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (!(scale_to_m >= 0 && std::isfinite(scale_to_m)))
    return fail(fmt::format("mesh.scale_to_m = {} must be >= 0 (0 = keep)", scale_to_m));
  if (!(margin_m >= 0 && std::isfinite(margin_m)))
    return fail(fmt::format("mesh.margin_m = {} must be >= 0", margin_m));
  if (up_axis < 0 || up_axis > 2) return fail(fmt::format("mesh.up_axis = {} must be 0, 1 or 2", up_axis));
  return true;
}

namespace {

// Assimp's OFF loader allocates for the vertex and face counts of the header
// before reading them (a fuzzed 219-byte file asked for 38 GB). Every vertex
// and face takes at least one byte, so neither count may exceed the file size.
void CheckOffCounts(const std::filesystem::path& path) {
  std::ifstream in(path);  // the header only; Assimp reads the file next
  std::string magic;
  in >> magic;
  if (magic != "OFF") return;  // COFF, NOFF, ...: left to Assimp
  long long vertices = -1, faces = -1;
  if (!(in >> vertices >> faces)) return;
  const auto size = static_cast<long long>(std::filesystem::file_size(path));
  if (vertices < 0 || faces < 0 || vertices > size || faces > size)
    throw FormatError(path, fmt::format("OFF header declares {} vertices and {} faces; the file has "
                                        "{} bytes", vertices, faces, size));
}

}  // namespace

Scene MakeMeshScene(const std::filesystem::path& path, const std::string& label,
                    const MeshSceneOptions& options) {
  std::string why;
  if (!options.Check(&why)) throw ValueError(why);
  if (!std::filesystem::exists(path)) throw IoError(path, "mesh file does not exist");
  // Assimp's PLY loader reads past the end of a binary file whose header is
  // cut (a SEGV found by fuzzing): semrec's own reader checks header and body
  // first, so Assimp only sees PLY files that one accepts.
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".ply") (void)ReadPly(path);
  if (ext == ".off") CheckOffCounts(path);
  Assimp::Importer importer;
  // Read and validate first, post-process second: loaders (OFF) can leave a
  // face index past the vertices or a wrong mPrimitiveTypes, and Assimp's
  // Triangulate then hits an ai_assert that aborts the process (found by
  // fuzzing). Primitive types are recomputed from the faces before it runs.
  const aiScene* ai = importer.ReadFile(path.string(), aiProcess_ValidateDataStructure);
  if (ai && ai->mRootNode) {
    for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
      aiMesh* mesh = ai->mMeshes[m];
      unsigned types = 0;
      for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        const unsigned n = mesh->mFaces[f].mNumIndices;
        if (n == 0) throw FormatError(path, fmt::format("face {} has no vertices", f));
        types |= n == 1 ? aiPrimitiveType_POINT
                 : n == 2 ? aiPrimitiveType_LINE
                 : n == 3 ? aiPrimitiveType_TRIANGLE
                          : aiPrimitiveType_POLYGON;
      }
      mesh->mPrimitiveTypes = types;
    }
    ai = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                      aiProcess_PreTransformVertices | aiProcess_SortByPType);
  }
  if (!ai || !ai->mRootNode)
    throw IoError(path, fmt::format("Assimp cannot read it: {}", importer.GetErrorString()));
  const Eigen::Matrix3d zup_from_file = ZUpFromAxis(options.up_axis);
  std::vector<Eigen::Vector3d> verts;
  std::vector<Eigen::Vector3i> tris;
  for (unsigned m = 0; m < ai->mNumMeshes; ++m) {
    const aiMesh* mesh = ai->mMeshes[m];
    const int base = static_cast<int>(verts.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      verts.push_back(zup_from_file * Eigen::Vector3d(p.x, p.y, p.z));
      if (!verts.back().allFinite()) throw FormatError(path, fmt::format("vertex {} is not finite", v));
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw FormatError(path, fmt::format("face {} uses vertex {} of {}", f, face.mIndices[k],
                                              mesh->mNumVertices));
      tris.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                        base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (tris.empty()) throw FormatError(path, "the file holds no triangles");
  Eigen::AlignedBox3d box;
  for (const auto& v : verts) box.extend(v);
  const double extent = box.sizes().maxCoeff();
  if (!(extent > 0)) throw FormatError(path, "the mesh has zero extent");
  const double s = options.scale_to_m > 0 ? options.scale_to_m / extent : 1.0;
  const Eigen::Vector3d shift(-box.center().x(), -box.center().y(), -box.min().z());
  Scene scene(LabelSet::DefaultUrban());
  int l = scene.labels.Find(label);
  if (l < 0) {
    LabelSet labels = scene.labels;
    l = labels.Add(label, {200, 120, 40});
    scene = Scene(labels);
  }
  if (l == 0) throw ValueError(fmt::format("--label '{}' is free space; name an occupied class", label));
  TerrainOptions terrain;
  const double half = 0.5 * s * std::max(box.sizes().x(), box.sizes().y()) + options.margin_m;
  terrain.extent_m = Eigen::AlignedBox2d(Eigen::Vector2d(-half, -half), Eigen::Vector2d(half, half));
  terrain.relief_m = 0.0;
  AddTerrain(scene, terrain);
  scene.BeginSolid(path.stem().string(), l);
  const int base = static_cast<int>(scene.vertices.size());
  for (const auto& v : verts) scene.AddVertex(s * (v + shift) - Eigen::Vector3d(0, 0, 0.05));
  double six_v = 0;
  for (const auto& t : tris)
    six_v += scene.vertices[base + t[0]].dot(scene.vertices[base + t[1]].cross(scene.vertices[base + t[2]]));
  for (const auto& t : tris) {
    if (six_v >= 0)
      scene.AddTriangle(base + t[0], base + t[1], base + t[2], SurfaceKind::kGeneric);
    else
      scene.AddTriangle(base + t[0], base + t[2], base + t[1], SurfaceKind::kGeneric);
  }
  scene.Validate();
  return scene;
}

}  // namespace semrec
