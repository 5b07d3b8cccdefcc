#include "engine/volume/vdb_tree_check.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <map>
#include <set>
#include <vector>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/volume/vdb_byte_reader.h"
#include "engine/volume/vdb_meta_check.h"

namespace semrec {
namespace {

// io::COMPRESS_* (openvdb/io/Compression.h).
constexpr std::uint32_t kZip = 0x1, kActiveMask = 0x2, kBlosc = 0x4;
// Per-node metadata byte of io::readCompressedValues.
constexpr std::int8_t kNoMaskAndOneInactiveVal = 2, kMaskAndNoInactiveVals = 3,
                      kMaskAndOneInactiveVal = 4, kMaskAndTwoInactiveVals = 5,
                      kNoMaskAndAllVals = 6;
// Node masks of the 5-4-3 tree, in bytes: 8^3, 16^3 and 32^3 bits.
constexpr int kLeafMaskBytes = 64, kLowerMaskBytes = 512, kUpperMaskBytes = 4096;
constexpr int kBloscHeaderBytes = VdbByteReader::kBloscHeaderBytes;

// Bytes each map type's read() consumes (openvdb/math/Maps.h): a Mat4d for the
// affine maps, Vec3d members for the others. semrec writes UniformScaleTranslateMap.
int MapBytes(const std::string& type) {
  static const std::map<std::string, int> kBytes = {
      {"AffineMap", 128},        {"UnitaryMap", 128},         {"ScaleMap", 120},
      {"UniformScaleMap", 120},  {"TranslationMap", 24},      {"ScaleTranslateMap", 144},
      {"UniformScaleTranslateMap", 144}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? -1 : it->second;
}

// The upper internal node spans 32 x 16 x 8 voxels per axis: root keys are
// multiples of it in every file OpenVDB writes.
constexpr std::int32_t kRootKeyAlign = 4096;

struct Mask {
  std::vector<std::uint8_t> bytes;
  int CountOn() const {
    int n = 0;
    for (size_t i = 0; i + 8 <= bytes.size(); i += 8) {
      std::uint64_t w;
      std::memcpy(&w, &bytes[i], 8);
      n += std::popcount(w);
    }
    return n;
  }
  bool IsOn(int i) const { return (bytes[static_cast<size_t>(i) >> 3] >> (i & 7)) & 1; }
  bool Overlaps(const Mask& o) const {
    for (size_t i = 0; i < bytes.size(); ++i)
      if (bytes[i] & o.bytes[i]) return true;
    return false;
  }
};

// A leaf's value mask as the topology gave it: the buffers must repeat it
// (with a seekable stream OpenVDB uses the topology's copy, else the buffers').
using LeafMask = std::array<std::uint8_t, kLeafMaskBytes>;
using Key = std::array<std::int32_t, 3>;

class TreeWalk {
 public:
  TreeWalk(VdbByteReader& r, const VdbGridLayout& grid, int value_bytes, bool from_half)
      : r_(r), grid_(grid), value_bytes_(value_bytes), from_half_(from_half) {}

  void Topology() {
    // OpenVDB writes 1 and only warns on other counts (reading as if 1).
    const auto buffers = r_.Value<std::int32_t>("tree buffer count");
    if (buffers != 1) Fail(fmt::format("tree buffer count {} (OpenVDB writes 1)", buffers));
    r_.Skip(value_bytes_, "root background");
    const auto num_tiles = r_.Value<std::uint32_t>("root tile count");
    const auto num_children = r_.Value<std::uint32_t>("root child count");
    std::set<Key> keys;  // tiles' and children's: one table in RootNode
    for (std::uint32_t t = 0; t < num_tiles; ++t) {
      RootKey("root tile", &keys);
      r_.Skip(value_bytes_, "root tile value");
      const auto active = r_.Value<std::uint8_t>("root tile active flag");
      if (active > 1) Fail(fmt::format("root tile {} has active flag {} (not 0 or 1)", t, active));
    }
    for (std::uint32_t c = 0; c < num_children; ++c) {
      const Key key = RootKey("root child", &keys);
      std::vector<LeafMask> leaves;
      Internal(kUpperMaskBytes, &leaves);
      // The root keeps its children in a map by origin; the buffers follow
      // the map's (lexicographic) order.
      children_[key] = std::move(leaves);
    }
  }

  std::int64_t num_leaves() const {
    std::int64_t n = 0;
    for (const auto& [key, leaves] : children_) n += static_cast<std::int64_t>(leaves.size());
    return n;
  }

  void Buffers() {
    for (const auto& [origin, leaves] : children_) {
      for (const LeafMask& leaf : leaves) {
        const Mask mask = ReadMask(kLeafMaskBytes, "leaf buffer value mask");
        if (!std::equal(leaf.begin(), leaf.end(), mask.bytes.begin()))
          Fail(fmt::format("the leaf buffer at offset {} repeats a value mask other than its "
                           "topology's", r_.pos() - kLeafMaskBytes));
        Values(kLeafMaskBytes * 8, kLeafMaskBytes, mask.CountOn(), "leaf");
      }
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw FormatError(r_.path(), fmt::format("corrupt VDB file: grid '{}': {}", grid_.name, what));
  }

  // A root key: aligned to the upper node's size (unaligned keys reach
  // undefined behaviour in RootNode's lookups) and not repeated (OpenVDB
  // would drop the earlier node or tile).
  Key RootKey(const char* what, std::set<Key>* seen) {
    Key key;
    r_.Read(key.data(), sizeof(key), what);
    for (std::int32_t v : key)
      if (v % kRootKeyAlign != 0)
        Fail(fmt::format("{} at ({}, {}, {}) is not aligned to {} voxels", what, key[0], key[1],
                         key[2], kRootKeyAlign));
    if (!seen->insert(key).second)
      Fail(fmt::format("two root entries at ({}, {}, {})", key[0], key[1], key[2]));
    return key;
  }

  Mask ReadMask(int bytes, const char* what) {
    Mask m;
    m.bytes.resize(static_cast<size_t>(bytes));
    r_.Read(m.bytes.data(), bytes, what);
    return m;
  }

  // InternalNode::readTopology: child mask, value mask, the node's values,
  // then each child in mask order.
  void Internal(int mask_bytes, std::vector<LeafMask>* leaves) {
    const Mask child = ReadMask(mask_bytes, "internal node child mask");
    const Mask value = ReadMask(mask_bytes, "internal node value mask");
    // A slot is a child or a tile value; OpenVDB never sets both bits, and
    // its value iterators would read the child pointer as a value.
    if (child.Overlaps(value))
      Fail(fmt::format("an internal node before offset {} marks slots as both child and active "
                       "value", r_.pos()));
    Values(mask_bytes * 8, mask_bytes, value.CountOn(), "internal node");
    for (int i = 0; i < mask_bytes * 8; ++i) {
      if (!child.IsOn(i)) continue;
      if (mask_bytes == kUpperMaskBytes) {
        Internal(kLowerMaskBytes, leaves);
      } else {
        const Mask leaf = ReadMask(kLeafMaskBytes, "leaf value mask");
        LeafMask m;
        std::copy(leaf.bytes.begin(), leaf.bytes.end(), m.begin());
        leaves->push_back(m);
      }
    }
  }

  // io::readCompressedValues: metadata byte, optional inactive values and
  // selection mask, then the (active or all) values as one chunk.
  void Values(int num_values, int mask_bytes, int active, const char* node) {
    const auto meta = r_.Value<std::int8_t>("node value metadata");
    if (meta == kNoMaskAndOneInactiveVal || meta == kMaskAndOneInactiveVal ||
        meta == kMaskAndTwoInactiveVals)
      r_.Skip(value_bytes_, "inactive value");
    if (meta == kMaskAndTwoInactiveVals) r_.Skip(value_bytes_, "second inactive value");
    if (meta == kMaskAndNoInactiveVals || meta == kMaskAndOneInactiveVal ||
        meta == kMaskAndTwoInactiveVals)
      r_.Skip(mask_bytes, "selection mask");
    const bool only_active = (grid_.compression & kActiveMask) && meta != kNoMaskAndAllVals;
    Chunk(only_active ? active : num_values, node);
  }

  // io::readData / HalfReader: raw, zip or blosc, each chunk prefixed by its
  // size (negative: stored uncompressed).
  void Chunk(std::int64_t count, const char* node) {
    if (from_half_ && count < 1) return;  // HalfReader reads nothing then
    const std::int64_t bytes = count * (from_half_ ? 2 : value_bytes_);
    if (!(grid_.compression & (kBlosc | kZip))) {
      r_.Skip(bytes, "uncompressed values");
      return;
    }
    const bool blosc = grid_.compression & kBlosc;  // blosc wins when both are set
    const std::int64_t at = r_.pos();
    const auto n = r_.Value<std::int64_t>(blosc ? "blosc chunk size" : "zip chunk size");
    if (n <= 0) {
      if (n != -bytes)
        Fail(fmt::format("the {} values at offset {} have chunk size {} (negative: stored "
                         "uncompressed); the node holds {} values, {} bytes", node, at, n, count,
                         bytes));
      r_.Skip(bytes, "uncompressed chunk");
      return;
    }
    r_.Require(n, blosc ? "blosc chunk" : "zip chunk");
    if (blosc) {
      // blosc_decompress trusts its header (c-blosc 1 takes no source size):
      // its compressed size must be the chunk's, its uncompressed size the node's.
      if (n < kBloscHeaderBytes)
        Fail(fmt::format("the blosc chunk at offset {} has {} bytes, less than its header", at, n));
      const auto [nbytes, cbytes] = r_.BloscHeader("blosc header");
      if (cbytes != n || nbytes != bytes)
        Fail(fmt::format("the blosc chunk of {} values at offset {} ({} bytes) claims {} "
                         "compressed and {} uncompressed bytes; expected {} and {}",
                         node, at, n, cbytes, nbytes, n, bytes));
      r_.Skip(n - kBloscHeaderBytes, "blosc chunk");
    } else {
      r_.Skip(n, "zip chunk");  // zlib's uncompress bounds both buffers
    }
  }

  VdbByteReader& r_;
  const VdbGridLayout& grid_;
  const int value_bytes_;
  const bool from_half_;
  std::map<Key, std::vector<LeafMask>> children_;
};

}  // namespace

void CheckVdbGridTree(VdbByteReader& r, const VdbGridLayout& grid, const VdbMetaInfo& meta,
                      const std::string& map_type) {
  const auto fail = [&](const std::string& what) {
    throw FormatError(r.path(), fmt::format("corrupt VDB file: grid '{}': {}", grid.name, what));
  };
  const int map_bytes = MapBytes(map_type);
  if (map_bytes < 0)
    fail(fmt::format("transform '{}' is not a linear map (semrec writes "
                     "UniformScaleTranslateMap)", map_type));
  r.Skip(map_bytes, "transform");

  static const std::string kHalf = "_HalfFloat";
  std::string type = grid.type;
  const bool half = type.size() > kHalf.size() && type.ends_with(kHalf);
  if (half) type.resize(type.size() - kHalf.size());
  // The value types of semrec's grids: float occupancies and distances, int32 labels.
  int value_bytes = 0;
  bool real = false;
  if (type == "Tree_float_5_4_3") {
    value_bytes = 4;
    real = true;
  } else if (type == "Tree_int32_5_4_3") {
    value_bytes = 4;
  } else {
    fail(fmt::format("grid type '{}' is not one semrec writes (Tree_float_5_4_3, "
                     "Tree_int32_5_4_3)", grid.type));
  }

  // OpenVDB takes the half-float choice from the grid's metadata (its own
  // readMeta replaces the flag the type suffix set); writers set both.
  const bool meta_half = meta.save_float_as_half.value_or(false);
  if (meta_half != half)
    fail(fmt::format("the type '{}' and the metadata is_saved_as_half_float ({}) disagree",
                     grid.type, meta_half));

  TreeWalk walk(r, grid, value_bytes, half && real);
  r.set_end(grid.block_pos, "its grid's block position");
  walk.Topology();
  if (r.pos() != grid.block_pos)
    fail(fmt::format("the topology ends at byte {}, the block position is {}", r.pos(),
                     grid.block_pos));
  r.set_end(grid.end_pos, "its grid's end");
  walk.Buffers();
  if (r.pos() != grid.end_pos)
    fail(fmt::format("the leaf buffers end at byte {}, the grid at {}", r.pos(), grid.end_pos));
  // OpenVDB allocates the delayed-load table by its own count: one per leaf.
  if (meta.delayed_load_count && *meta.delayed_load_count != walk.num_leaves())
    fail(fmt::format("file_delayed_load has {} entries for {} leaves", *meta.delayed_load_count,
                     walk.num_leaves()));
  r.reset_end();
}

}  // namespace semrec
