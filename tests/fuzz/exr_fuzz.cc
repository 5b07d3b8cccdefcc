// Fuzzes the OpenEXR reader and the typed map readers on top of it.
#include "engine/image/exr_io.h"
#include "engine/image/map_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("map.exr", data, size);
  fuzz::ExpectTypedErrors([&] { ReadExr(path); });
  fuzz::ExpectTypedErrors([&] { ReadDepthMap(path); });
  fuzz::ExpectTypedErrors([&] { ReadScoreMap(path, {"free", "building"}); });
  return 0;
}
