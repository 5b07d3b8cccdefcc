// Fuzzes the prior file reader (label pairs -> Wulff shapes).
#include "priors/prior_set.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("prior.json", data, size);
  fuzz::ExpectTypedErrors([&] { ReadPriorFile(path); });
  return 0;
}
