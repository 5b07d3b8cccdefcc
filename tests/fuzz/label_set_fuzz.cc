// Fuzzes the label set JSON reader (LabelSet::Load).
#include "engine/core/label_set.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("labels.json", data, size);
  fuzz::ExpectTypedErrors([&] { LabelSet::Load(path); });
  return 0;
}
