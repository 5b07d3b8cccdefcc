// Fuzzes the .vdb labelled-volume loader (structure check, then OpenVDB).
#include "engine/volume/volume_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("labels.vdb", data, size);
  fuzz::ExpectTypedErrors([&] { LoadVolume(path); });
  return 0;
}
