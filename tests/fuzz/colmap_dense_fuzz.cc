// Fuzzes COLMAP's dense map reader (depth/normal .bin) and the typed map
// checks on top of it.
#include "engine/image/colmap_map_io.h"
#include "engine/image/map_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("map.geometric.bin", data, size);
  fuzz::ExpectTypedErrors([&] { ReadColmapMap(path); });
  fuzz::ExpectTypedErrors([&] { ReadDepthMap(path); });
  fuzz::ExpectTypedErrors([&] { ReadNormalMap(path); });
  return 0;
}
