// Inputs that the libFuzzer harnesses (tests/fuzz) found crashing the synth
// readers; each must now fail with a typed error naming the file.
#include <string>

#include <gtest/gtest.h>

#include "engine/core/errors.h"
#include "engine/synth/cityjson.h"
#include "engine/synth/mesh_import.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

template <typename F>
void ExpectErrorNaming(const std::filesystem::path& path, F read) {
  try {
    read();
    ADD_FAILURE() << "no error for " << path;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

// fuzz_mesh_import: an OFF file whose vertex lines were cut, so that face
// lines are read as vertices and a face indexes past them. Assimp's
// Triangulate step hit an ai_assert and aborted the process.
TEST(FuzzRegression, OffFaceIndexPastTheVerticesIsAnError) {
  testing::ScratchDir dir;
  const auto path = dir / "cut.off";
  testing::WriteBytes(path, "OFF\n4 4 0\n0 00 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 4\n");
  ExpectErrorNaming(path, [&] { MakeMeshScene(path, "building", {.scale_to_m = 10.0}); });
}

// fuzz_mesh_import: a binary PLY whose faces left Assimp's mPrimitiveTypes
// wrong; Triangulate's ai_assert aborted the process.
TEST(FuzzRegression, PlyWithWrongPrimitiveTypesIsNotAnAbort) {
  testing::ScratchDir dir;
  const auto path = dir / "faces.ply";
  static const char kBytes[] =
      "\x70\x6c\x79\x0a\x66\x6f\x72\x6d\x61\x74\x20\x62\x69\x6e\x61\x72\x79\x5f\x6c\x69\x74\x74"
      "\x6c\x65\x5f\x65\x6e\x64\x69\x61\x6e\x20\x31\x2e\x30\x0a\x63\x6f\x6d\x6d\x65\x6e\x74\x20"
      "\x77\x72\x69\x74\x74\x65\x6e\x20\x62\x79\x20\x73\x65\x6d\x72\x65\x63\x0a\x65\x6c\x65\x6d"
      "\x65\x6e\x74\x20\x76\x65\x72\x74\x65\x78\x20\x34\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20"
      "\x64\x6f\x75\x62\x6c\x65\x20\x78\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62"
      "\x6c\x21\x20\x79\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x64\x6f\x75\x62\x6c\x65\x20\x7a"
      "\x0a\x65\x6c\x65\x6d\x65\x6e\x74\x20\x66\x61\x63\x65\x20\x34\x0a\x70\x72\x6f\x70\x65\x72"
      "\x74\x79\x20\x6c\x69\x73\x74\x20\x75\x63\x68\x61\x72\x20\x69\x6e\x74\x20\x76\x65\x72\x74"
      "\x65\x78\x5f\x69\x6e\x64\x69\x63\x65\x73\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x75\x63"
      "\x68\x61\x72\x20\x6c\x61\x62\x65\x6c\x0a\x70\x72\x6f\x70\x65\x72\x74\x79\x20\x75\x63\x68"
      "\x61\x72\x20\x6f\x74\x68\x65\x72\x5f\x6c\x61\x62\x65\x6c\x0a\x65\x6e\x64\x5f\x68\x65\x61"
      "\x64\x65\x72\x0a\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\xf0\x3f\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xf0\x3f\x03\x00\x00\x00\x00\x02\x00\x00\x00\x01"
      "\x00\x00\x00\x02\x00\x03\x00\x00\x00\x00\x01\x00\x00\x00\x03\x00\x00\x00\x02\x00\x03\x00"
      "\x00\x00\x00\x03\x00\x00\x00\x02\x00\x00\x00\x01\x00\x03\x01\x00\x00\x00\x02\x00\x00\x00"
      "\x03\x00\x00\x00\x02\x01";
  testing::WriteBytes(path, std::string(kBytes, sizeof(kBytes) - 1));
  try {
    MakeMeshScene(path, "building", {.scale_to_m = 10.0});  // a scene is fine too
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
}

// CityJSON nested 200 000 levels deep (a hand-made input; libFuzzer's length
// limit stops short of it): the error message's json::dump() recursed until
// the stack overflowed (SIGSEGV).
TEST(FuzzRegression, DeeplyNestedCityJsonIsAnError) {
  testing::ScratchDir dir;
  const auto path = dir / "deep.json";
  const int n = 200000;
  testing::WriteBytes(path, R"({"type":"CityJSON","version":"2.0","CityObjects":{},"vertices":[)" +
                                std::string(n, '[') + std::string(n, ']') + "]}");
  ExpectErrorNaming(path, [&] { ReadCityJson(path); });
}

}  // namespace
}  // namespace semrec
