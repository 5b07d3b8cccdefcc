// Fuzzes the CityJSON reader and the triangulation of each building.
#include <vector>

#include "engine/synth/cityjson.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  using namespace semrec;
  const auto path = fuzz::WriteInput("city.json", data, size);
  fuzz::ExpectTypedErrors([&] {
    const CityJsonModel model = ReadCityJson(path);
    for (const CityJsonObject& object : model.buildings) {
      std::vector<Eigen::Vector3d> triangles;
      std::vector<CityJsonSurface> surfaces;
      TriangulateObject(model, object, Eigen::Vector3d::Zero(), &triangles, &surfaces);
    }
  });
  return 0;
}
