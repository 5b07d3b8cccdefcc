// Fuzzes the object shape prior reader (.vdb: structure check, OpenVDB, then
// the prior's metadata and distance grids).
#include "priors/object_prior_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("car_prior.vdb", data, size);
  fuzz::ExpectTypedErrors([&] { LoadObjectPrior(path); });
  return 0;
}
