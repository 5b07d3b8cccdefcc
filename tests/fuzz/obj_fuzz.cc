// Fuzzes semrec's own OBJ mesh reader (with and without a label set).
#include "engine/core/label_set.h"
#include "engine/mesh/obj_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("mesh.obj", data, size);
  fuzz::ExpectTypedErrors([&] { ReadObj(path); });
  fuzz::ExpectTypedErrors([&] { ReadObj(path, LabelSet::DefaultUrban()); });
  return 0;
}
