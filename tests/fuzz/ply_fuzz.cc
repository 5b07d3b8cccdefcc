// Fuzzes semrec's own PLY mesh reader.
#include "engine/mesh/ply_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("mesh.ply", data, size);
  fuzz::ExpectTypedErrors([&] { ReadPly(path); });
  return 0;
}
