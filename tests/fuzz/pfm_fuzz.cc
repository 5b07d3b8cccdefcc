// Fuzzes the PFM reader and the typed map readers on top of it.
#include "engine/image/map_io.h"
#include "engine/image/pfm_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("map.pfm", data, size);
  fuzz::ExpectTypedErrors([&] { ReadPfm(path); });
  fuzz::ExpectTypedErrors([&] { ReadDepthMap(path); });
  fuzz::ExpectTypedErrors([&] { ReadNormalMap(path); });
  return 0;
}
