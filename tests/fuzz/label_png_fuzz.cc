// Fuzzes the label image readers: grey 8/16-bit PNG and colour PNG mapped
// through a colour table.
#include <array>

#include "engine/image/label_png_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("labels.png", data, size);
  fuzz::ExpectTypedErrors([&] { ReadLabelPng(path); });
  static const std::array<LabelColor, 3> kTable = {
      LabelColor{{0, 0, 0}, 0}, LabelColor{{255, 0, 0}, 1}, LabelColor{{0, 255, 0}, 2}};
  fuzz::ExpectTypedErrors([&] { ReadLabelColorPng(path, kTable, 7); });
  fuzz::ExpectTypedErrors([&] { ReadLabelColorPng(path, kTable); });
  return 0;
}
