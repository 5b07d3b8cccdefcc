// Fuzzes the Strecha .camera reader (fountain-P11's K, distortion, R, C, size).
#include "engine/dataset/strecha.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("0000.png.camera", data, size);
  Camera camera;
  Rigid3d cam_from_world;
  fuzz::ExpectTypedErrors([&] { ReadStrechaCamera(path, &camera, &cam_from_world); });
  return 0;
}
