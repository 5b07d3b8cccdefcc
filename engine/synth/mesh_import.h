// Any mesh Assimp reads (OBJ, PLY, OFF, AC3D, STL, ...) as one closed solid of
// one class on a ground slab, for `semrec synth --mesh FILE --label NAME`.
// The mesh's `up_axis` becomes +z by ZUpFromAxis (engine/camera/up_axis.h,
// as the object prior's normalisation: a y-up OBJ gets x = z, y = x, z = y), then it is centred horizontally and stood on the
// ground (its lowest point 5 cm below the terrain), units taken as metres;
// `scale_to_m` resizes it so that its largest extent becomes that many metres
// (0 = keep).
//
//   Scene scene = MakeMeshScene("bunny.obj", "building", {.scale_to_m = 10});
#pragma once

#include <filesystem>
#include <string>

#include "engine/synth/scene.h"

namespace semrec {

struct MeshSceneOptions {
  // Largest extent of the mesh after scaling, metres (0 = keep its size).
  double scale_to_m = 0.0;
  // Ground margin around the mesh, metres (>= 0).
  double margin_m = 10.0;
  // Axis of the file that points up (0, 1, 2).
  int up_axis = 2;
  bool Check(std::string* why) const;
};

// Throws IoError when Assimp cannot read the file (its message included),
// FormatError when it holds no triangles or a non-finite vertex.
Scene MakeMeshScene(const std::filesystem::path& path, const std::string& label,
                    const MeshSceneOptions& options = {});

}  // namespace semrec
