// Writes the seed corpora of the fuzz harnesses with semrec's own writers:
//   fuzz_make_corpus tests/fuzz/corpus
// Each seed is tiny (a few pixels, voxels, vertices) so that libFuzzer mutates
// structure rather than bulk. Hand-written seeds (CityJSON, config JSON, OFF)
// are files in the corpus folders, not made here.
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/label_set.h"
#include "engine/dataset/colmap_model.h"
#include "engine/image/colmap_map_io.h"
#include "engine/image/label_png_io.h"
#include "engine/image/map_io.h"
#include "engine/mesh/obj_io.h"
#include "engine/mesh/ply_io.h"
#include "engine/volume/labeled_volume.h"
#include "engine/volume/volume_io.h"
#include "priors/builtin_priors.h"
#include "priors/prior_set.h"
#include "tests/fuzz/fuzz_support.h"

namespace fs = std::filesystem;
using namespace semrec;

namespace {

Dataset TinyDataset() {
  Dataset d;
  d.cameras[1] = Camera::Create(CameraModel::kSimpleRadial, 8, 6, {7.0, 4.0, 3.0, -0.01});
  d.cameras[2] = Camera::Create(CameraModel::kPinhole, 4, 4, {3.0, 3.5, 2.0, 2.0});
  for (std::uint32_t i = 1; i <= 2; ++i) {
    View v;
    v.image_id = i;
    v.name = "img" + std::to_string(i) + ".png";
    v.camera_id = i;
    v.cam_from_world.translation = Eigen::Vector3d(0.5 * i, -0.25, 2.0);
    v.points2d = {{Eigen::Vector2d(1.5, 2.5), 7}, {Eigen::Vector2d(3.25, 1.0), kInvalidPoint3DId}};
    d.views.push_back(v);
  }
  SparsePoint p;
  p.id = 7;
  p.xyz = Eigen::Vector3d(0.1, 0.2, 0.3);
  p.rgb = {10, 20, 30};
  p.error_px = 0.5;
  p.track = {{1, 0}, {2, 0}};
  d.points.push_back(p);
  return d;
}

// The three model files joined by the harness's separator.
std::string JoinedModel(const fs::path& dir, const std::string& ext) {
  std::string out;
  for (const char* f : {"cameras", "images", "points3D"}) {
    if (!out.empty()) out += fuzz::kFileSeparator;
    out += ReadFileToString(dir / (std::string(f) + ext));
  }
  return out;
}

FloatImage Ramp(int w, int h, std::vector<std::string> names, float scale) {
  FloatImage im(w, h, std::move(names));
  for (size_t i = 0; i < im.data.size(); ++i) im.data[i] = scale * static_cast<float>(i % 5);
  return im;
}

TriMesh Tetrahedron() {
  TriMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.face_labels = {2, 2, 1, 2};
  m.face_other_labels = {0, 0, 0, 1};
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus CORPUS_DIR\n");
    return 2;
  }
  const fs::path root = argv[1];
  const fs::path tmp = fuzz::ScratchDir();
  auto out = [&](const std::string& reader, const std::string& name) {
    fs::create_directories(root / reader);
    return root / reader / name;
  };

  const Dataset d = TinyDataset();
  WriteColmapModel(d, tmp / "txt", ColmapModelFormat::kText);
  WriteTextFileAtomically(out("colmap_text", "tiny_model"), JoinedModel(tmp / "txt", ".txt"));
  WriteColmapModel(d, tmp / "bin", ColmapModelFormat::kBinary);
  WriteTextFileAtomically(out("colmap_binary", "tiny_model"), JoinedModel(tmp / "bin", ".bin"));

  const FloatImage depth = Ramp(3, 2, {"Z"}, 0.5f);
  FloatImage normals(2, 2, {"nx", "ny", "nz"});
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) normals.at(x, y, 2) = 1.0f;
  WriteColmapMap(out("colmap_dense", "depth_3x2.bin"), depth);
  WriteColmapMap(out("colmap_dense", "normals_2x2.bin"), normals);
  WriteDepthMap(out("exr", "depth_half.exr"), depth, {.pixel_type = ExrPixelType::kHalf});
  WriteDepthMap(out("exr", "depth_float.exr"), depth);
  WriteScoreMap(out("exr", "scores.exr"), Ramp(2, 2, {"free", "building"}, 0.25f));
  WriteDepthMap(out("pfm", "depth.pfm"), depth);
  WriteNormalMap(out("pfm", "normals.pfm"), normals);

  const TriMesh mesh = Tetrahedron();
  WritePly(out("ply", "tetra.ply"), mesh);
  WriteObj(out("obj", "tetra.obj"), mesh, LabelSet::DefaultUrban());
  // Assimp entry: first byte picks the extension (0 = .obj, 1 = .ply).
  WriteTextFileAtomically(out("mesh_import", "tetra_obj"),
                          std::string(1, '\0') + ReadFileToString(root / "obj" / "tetra.obj"));
  WriteTextFileAtomically(out("mesh_import", "tetra_ply"),
                          std::string(1, '\1') + ReadFileToString(root / "ply" / "tetra.ply"));

  const LabelSet labels = LabelSet::DefaultUrban();
  WritePriorFile(out("prior_file", "hand_urban.json"), HandUrbanPrior(labels, 1.0, 2));
  WritePriorFile(out("prior_file", "isotropic.json"), IsotropicPrior(3, 0.5));
  WriteTextFileAtomically(out("label_set", "urban.json"), labels.ToJson().dump(2));

  GridSpec spec;
  spec.dims = Eigen::Vector3i(2, 2, 2);
  spec.voxel_size_m = 0.5;
  LabeledVolume volume(LabelSet::DefaultUrban(), spec);
  volume.SetLabel({0, 0, 0}, 1);
  volume.SetLabel({1, 1, 1}, 2);
  SaveVolume(out("vdb", "labels_2x2x2.vdb"), volume);

  LabelImage label_image(3, 2);
  label_image.at(1, 0) = 1;
  label_image.at(2, 1) = 2;
  WriteLabelPng(out("label_png", "grey8.png"), label_image, LabelPngBits::k8);
  label_image.at(0, 1) = 300;
  WriteLabelPng(out("label_png", "grey16.png"), label_image, LabelPngBits::k16);
  label_image.at(0, 1) = 0;
  const LabelColor table[] = {{{0, 0, 0}, 0}, {{255, 0, 0}, 1}, {{0, 255, 0}, 2}};
  WriteLabelColorPng(out("label_png", "colour.png"), label_image, table);
  std::printf("seed corpora written under %s\n", root.c_str());
  return 0;
}
