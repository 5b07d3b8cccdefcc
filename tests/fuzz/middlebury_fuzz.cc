// Fuzzes the Middlebury _par.txt reader. Its views name images whose sizes it
// reads: the seed's image a.png (4x3) exists in the scratch folder, so that
// mutations get past the first view line.
#include "engine/dataset/middlebury.h"
#include "engine/image/label_png_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  static const bool image_written = [] {
    WriteLabelPng(fuzz::ScratchDir() / "a.png", LabelImage(4, 3));
    return true;
  }();
  (void)image_written;
  const auto path = fuzz::WriteInput("scene_par.txt", data, size);
  fuzz::ExpectTypedErrors([&] { ReadMiddlebury(path); });
  return 0;
}
