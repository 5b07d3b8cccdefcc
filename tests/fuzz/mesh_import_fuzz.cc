// Fuzzes the Assimp entry (`semrec synth --mesh`). The first byte picks the
// extension Assimp sees (OBJ, PLY, OFF, STL); the rest is the file.
#include "engine/synth/mesh_import.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".obj", ".ply", ".off", ".stl"};
  const std::string name = std::string("mesh") + kExtensions[data[0] % 4];
  const auto path = fuzz::WriteInput(name, data + 1, size - 1);
  fuzz::ExpectTypedErrors([&] { MakeMeshScene(path, "building", {.scale_to_m = 10.0}); });
  return 0;
}
