// Fuzzes the COLMAP text model reader: the input is cameras.txt, images.txt
// and points3D.txt joined by kFileSeparator.
#include "engine/dataset/colmap_model.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto parts = fuzz::SplitInput(data, size, 3);
  fuzz::WriteInput("model/cameras.txt", parts[0]);
  fuzz::WriteInput("model/images.txt", parts[1]);
  fuzz::WriteInput("model/points3D.txt", parts[2]);
  fuzz::ExpectTypedErrors(
      [] { ReadColmapModel(fuzz::ScratchDir() / "model", ColmapModelFormat::kText); });
  return 0;
}
