// Fuzzes the COLMAP binary model reader: the input is cameras.bin, images.bin
// and points3D.bin joined by kFileSeparator.
#include "engine/dataset/colmap_model.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto parts = fuzz::SplitInput(data, size, 3);
  fuzz::WriteInput("model/cameras.bin", parts[0]);
  fuzz::WriteInput("model/images.bin", parts[1]);
  fuzz::WriteInput("model/points3D.bin", parts[2]);
  fuzz::ExpectTypedErrors(
      [] { ReadColmapModel(fuzz::ScratchDir() / "model", ColmapModelFormat::kBinary); });
  return 0;
}
