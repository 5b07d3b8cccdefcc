// Fuzzes the segmentation network description reader (JSON: input size,
// channel order, normalisation, classes and their semrec labels).
#include "mvs/scores/model_description.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("network.json", data, size);
  fuzz::ExpectTypedErrors([&] { ReadModelDescription(path); });
  return 0;
}
