// The walk of CheckVdbFileStructure against OpenVDB's own writer: every
// layout OpenVDB writes for semrec's value types passes (and reads back), and
// fields corrupted at known offsets (chunks, metadata, header, root keys,
// node masks) are refused before OpenVDB reads them.
#include <climits>
#include <cstring>
#include <type_traits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/volume/labeled_volume_vdb.h"
#include "engine/volume/vdb_file_check.h"
#include "tests/support/test_support.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

// A tree with every node kind: a leaf of random values (random bits for
// int32: incompressible), a
// leaf with two inactive values besides the background (mask-compression
// metadata 5), an active tile in an internal node, a root tile.
template <typename GridT>
typename GridT::Ptr MakeGrid(const std::string& name, std::uint32_t seed) {
  using V = typename GridT::ValueType;
  auto grid = GridT::create(V(3));
  grid->setName(name);
  auto acc = grid->getAccessor();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::int32_t> bits(INT32_MIN, INT32_MAX);
  std::uniform_real_distribution<float> real(-1000.0f, 1000.0f);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k)
        acc.setValue(openvdb::Coord(i, j, k),
                     std::is_integral_v<V> ? V(bits(rng)) : V(real(rng)));
  for (int i = 0; i < 8; ++i) {
    acc.setValueOn(openvdb::Coord(16 + i, 0, 0), V(i));
    acc.setValueOff(openvdb::Coord(16 + i, 1, 0), V(i % 2 ? 11 : 12));
  }
  grid->tree().addTile(1, openvdb::Coord(128, 0, 0), V(5), true);        // lower internal tile
  grid->tree().addTile(3, openvdb::Coord(8192, 0, 0), V(6), true);       // root tile
  return grid;
}

void Write(const fs::path& path, const openvdb::GridPtrVec& grids, std::uint32_t compression) {
  openvdb::io::File file(path.string());
  file.setCompression(compression);
  file.write(grids);
  file.close();
}

template <typename GridT>
void ExpectSameValues(const GridT& a, const GridT& b) {
  EXPECT_EQ(a.activeVoxelCount(), b.activeVoxelCount());
  for (auto it = a.cbeginValueAll(); it; ++it) {
    if (!it.isVoxelValue()) continue;
    EXPECT_EQ(b.tree().getValue(it.getCoord()), *it) << it.getCoord();
  }
}

TEST(VdbTreeCheck, AcceptsEveryLayoutOpenVdbWritesForFloatAndInt32Grids) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  using openvdb::io::COMPRESS_ACTIVE_MASK;
  using openvdb::io::COMPRESS_BLOSC;
  using openvdb::io::COMPRESS_ZIP;
  const std::uint32_t modes[] = {0,
                                 COMPRESS_ZIP,
                                 COMPRESS_BLOSC,
                                 COMPRESS_ACTIVE_MASK,
                                 COMPRESS_ZIP | COMPRESS_ACTIVE_MASK,
                                 COMPRESS_BLOSC | COMPRESS_ACTIVE_MASK};
  for (std::uint32_t mode : modes) {
    for (bool half : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "compression " << mode << " half " << half);
      auto f = MakeGrid<openvdb::FloatGrid>("f", 1);
      f->setSaveFloatAsHalf(half);
      auto n = MakeGrid<openvdb::Int32Grid>("n", 2);
      const fs::path path = dir / ("grids_" + std::to_string(mode) + (half ? "h" : "") + ".vdb");
      Write(path, {f, n}, mode);
      EXPECT_NO_THROW(CheckVdbFileStructure(path));
      openvdb::io::File file(path.string());
      file.open(false);
      auto f2 = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid("f"));
      auto n2 = openvdb::gridPtrCast<openvdb::Int32Grid>(file.readGrid("n"));
      ASSERT_TRUE(f2 && n2);
      ExpectSameValues(*n, *n2);
      if (!half) ExpectSameValues(*f, *f2);
    }
  }
}

TEST(VdbTreeCheck, RefusesGridTypesSemrecDoesNotWrite) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  auto v = openvdb::Vec3SGrid::create();
  v->setName("v");
  v->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1, 2, 3));
  Write(dir / "vec.vdb", {v}, openvdb::io::COMPRESS_BLOSC);
  try {
    CheckVdbFileStructure(dir / "vec.vdb");
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("Tree_vec3s_5_4_3"), std::string::npos) << e.what();
  }
}

std::int64_t Int64At(const std::string& b, size_t at) {
  std::int64_t v;
  std::memcpy(&v, &b[at], 8);
  return v;
}
std::uint32_t Uint32At(const std::string& b, size_t at) {
  std::uint32_t v;
  std::memcpy(&v, &b[at], 4);
  return v;
}

// The random int32 leaf is incompressible: zip stores it raw, as size -2048
// then the 512 values. Claiming 4096 raw bytes would make OpenVDB 10 write
// 2048 bytes past the leaf's buffer (as the fuzzed object prior did).
TEST(VdbTreeCheck, UncompressedChunkLargerThanItsNodeIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "zip.vdb", {MakeGrid<openvdb::Int32Grid>("n", 1)}, openvdb::io::COMPRESS_ZIP);
  std::string bytes = ReadFileToString(dir / "zip.vdb");
  const std::int64_t raw = -2048;
  const size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&raw), 8));
  ASSERT_NE(at, std::string::npos);
  const std::int64_t bigger = -4096;
  std::memcpy(&bytes[at], &bigger, 8);
  testing::WriteBytes(dir / "bad.vdb", bytes);
  try {
    CheckVdbFileStructure(dir / "bad.vdb");
    FAIL() << "expected FormatError";
  } catch (const FormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("chunk size -4096"), std::string::npos) << what;
    EXPECT_NE(what.find("2048 bytes"), std::string::npos) << what;
    EXPECT_NE(what.find("offset " + std::to_string(at)), std::string::npos) << what;
  }
}

// A blosc chunk: int64 size n, then blosc's header with the uncompressed
// size at +4 and the compressed size (= n) at +12. Each header field that
// disagrees is refused; c-blosc 1 would trust it and read past the chunk.
TEST(VdbTreeCheck, BloscHeaderThatDisagreesWithItsChunkIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "blosc.vdb", {MakeGrid<openvdb::FloatGrid>("f", 1)}, openvdb::io::COMPRESS_BLOSC);
  const std::string good = ReadFileToString(dir / "blosc.vdb");
  size_t at = std::string::npos;  // the random leaf's chunk: 2048 uncompressed bytes
  for (size_t i = 0; i + 24 <= good.size() && at == std::string::npos; ++i) {
    const std::int64_t n = Int64At(good, i);
    if (n >= 16 && n < static_cast<std::int64_t>(good.size()) && Uint32At(good, i + 12) == 2048 &&
        Uint32At(good, i + 20) == static_cast<std::uint32_t>(n))
      at = i;
  }
  ASSERT_NE(at, std::string::npos) << "no blosc chunk of 2048 bytes found";
  for (int field : {12, 20}) {
    std::string bytes = good;
    const std::uint32_t more = Uint32At(bytes, at + field) + 4096;
    std::memcpy(&bytes[at + field], &more, 4);
    testing::WriteBytes(dir / "bad.vdb", bytes);
    try {
      CheckVdbFileStructure(dir / "bad.vdb");
      FAIL() << "expected FormatError for field " << field;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("blosc chunk"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("offset " + std::to_string(at)), std::string::npos)
          << e.what();
    }
  }
}

// Writes `bytes` and expects CheckVdbFileStructure to refuse it with `needle`.
void ExpectRefused(const fs::path& path, const std::string& bytes, const std::string& needle) {
  testing::WriteBytes(path, bytes);
  try {
    CheckVdbFileStructure(path);
    ADD_FAILURE() << "expected FormatError containing '" << needle << "'";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::string Le32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }
// A size-prefixed string as OpenVDB writes names and type names.
std::string VdbString(const std::string& s) { return Le32(static_cast<std::uint32_t>(s.size())) + s; }

size_t FindOnce(const std::string& bytes, const std::string& what) {
  const size_t at = bytes.find(what);
  EXPECT_NE(at, std::string::npos);
  EXPECT_EQ(bytes.find(what, at + 1), std::string::npos) << "pattern not unique";
  return at;
}

TEST(VdbFileCheck, HeaderFieldsOpenVdbWouldReadDifferentlyAreRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "g.vdb", {MakeGrid<openvdb::Int32Grid>("n", 4)}, openvdb::io::COMPRESS_BLOSC);
  const std::string good = ReadFileToString(dir / "g.vdb");
  std::string b = good;
  const std::uint32_t newer = 225;  // OpenVDB 10 would read it as 224
  std::memcpy(&b[8], &newer, 4);
  ExpectRefused(dir / "bad.vdb", b, "version 225 is newer");
  b = good;
  b[21 + 3] = ' ';  // boost's UUID parser skips whitespace: positions would diverge
  ExpectRefused(dir / "bad.vdb", b, "UUID");
}

// Typed metadata is read at its type's size whatever the file declares.
TEST(VdbFileCheck, MetadataOfTheWrongSizeOrABoolOtherThanZeroOrOneIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  auto grid = MakeGrid<openvdb::Int32Grid>("n", 5);
  grid->insertMeta("semrec_i", openvdb::Int32Metadata(7));
  grid->insertMeta("semrec_b", openvdb::BoolMetadata(true));
  Write(dir / "g.vdb", {grid}, openvdb::io::COMPRESS_BLOSC);
  const std::string good = ReadFileToString(dir / "g.vdb");
  std::string b = good;
  const size_t i = FindOnce(b, VdbString("semrec_i") + VdbString("int32") + Le32(4));
  b.replace(i + 12 + 9, 4, Le32(100));
  ExpectRefused(dir / "bad.vdb", b, "'semrec_i' of type int32 declares 100 bytes");
  b = good;
  const size_t k = FindOnce(b, VdbString("semrec_b") + VdbString("bool") + Le32(1));
  b[k + 12 + 8 + 4] = 2;
  ExpectRefused(dir / "bad.vdb", b, "'semrec_b' is a bool of value 2");
}

// OpenVDB takes half floats from is_saved_as_half_float, not the type suffix.
TEST(VdbFileCheck, HalfFloatFlagThatDisagreesWithTheTypeIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  auto grid = MakeGrid<openvdb::FloatGrid>("f", 6);
  grid->setSaveFloatAsHalf(true);
  Write(dir / "h.vdb", {grid}, openvdb::io::COMPRESS_NONE);
  std::string b = ReadFileToString(dir / "h.vdb");
  const size_t at = FindOnce(b, VdbString("is_saved_as_half_float") + VdbString("bool") + Le32(1));
  ASSERT_EQ(b[at + 26 + 8 + 4], 1);
  b[at + 26 + 8 + 4] = 0;  // full floats by metadata, half by type: 2x the bytes
  ExpectRefused(dir / "bad.vdb", b, "is_saved_as_half_float (false) disagree");
}

// The delayed-load table OpenVDB writes into every grid: one entry per leaf.
TEST(VdbFileCheck, DelayedLoadTableThatDisagreesWithTheTreeIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "g.vdb", {MakeGrid<openvdb::Int32Grid>("n", 7)}, openvdb::io::COMPRESS_BLOSC);
  std::string b = ReadFileToString(dir / "g.vdb");
  const size_t at = FindOnce(b, VdbString("file_delayed_load") + VdbString("__delayedload"));
  const size_t count_at = at + 21 + 17 + 4;
  std::uint32_t count;
  std::memcpy(&count, &b[count_at], 4);
  EXPECT_EQ(count, 2u);  // the random leaf and the leaf with inactive values
  b.replace(count_at, 4, Le32(count + 1000000));
  ExpectRefused(dir / "bad.vdb", b, "file_delayed_load");
}

// Root keys start the topology: after the transform (UniformScaleMap, 120
// bytes), the buffer count, the background, the tile and child counts and
// the one root tile (key, value, active flag).
TEST(VdbFileCheck, UnalignedOrRepeatedRootKeysAndChildSlotsWithValuesAreRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "g.vdb", {MakeGrid<openvdb::Int32Grid>("n", 8)}, openvdb::io::COMPRESS_BLOSC);
  const std::string good = ReadFileToString(dir / "g.vdb");
  const size_t topology = FindOnce(good, VdbString("UniformScaleMap")) + 19 + 120;
  std::uint32_t tiles, children;
  std::memcpy(&tiles, &good[topology + 8], 4);
  std::memcpy(&children, &good[topology + 12], 4);
  ASSERT_EQ(tiles, 1u);
  ASSERT_EQ(children, 1u);
  const size_t tile_key = topology + 16, child_key = tile_key + 12 + 4 + 1;
  std::string b = good;
  b.replace(child_key, 4, Le32(1));
  ExpectRefused(dir / "bad.vdb", b, "not aligned to 4096");
  b = good;
  b.replace(child_key, 12, good.substr(tile_key, 12));
  ExpectRefused(dir / "bad.vdb", b, "two root entries");
  b = good;
  const size_t child_mask = child_key + 12, value_mask = child_mask + 4096;
  ASSERT_EQ(good[child_mask] & 1, 1);  // slot 0 holds the lower node of the leaves
  b[value_mask] = static_cast<char>(b[value_mask] | 1);
  ExpectRefused(dir / "bad.vdb", b, "both child and active value");
}

// Every cut of a valid file is refused by the walk itself, before OpenVDB.
TEST(VdbTreeCheck, EveryTruncationIsRefused) {
  EnsureOpenVdbInitialized();
  ScratchDir dir;
  Write(dir / "g.vdb", {MakeGrid<openvdb::Int32Grid>("n", 3)},
        openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
  const std::string good = ReadFileToString(dir / "g.vdb");
  for (size_t cut = 0; cut < good.size(); cut += 7) {
    testing::WriteBytes(dir / "cut.vdb", good.substr(0, cut));
    EXPECT_THROW(CheckVdbFileStructure(dir / "cut.vdb"), FormatError) << cut;
  }
}

}  // namespace
}  // namespace semrec
