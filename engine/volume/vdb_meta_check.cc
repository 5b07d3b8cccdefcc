#include "engine/volume/vdb_meta_check.h"

#include <map>

#include <fmt/format.h>

#include "engine/core/errors.h"
#include "engine/volume/vdb_byte_reader.h"

namespace semrec {
namespace {

constexpr int kBloscHeaderBytes = VdbByteReader::kBloscHeaderBytes;
constexpr std::uint32_t kNoCompressedSizes = 0xffffffffu;
constexpr std::int64_t kBloscPadBytes = 128;  // compression::BLOSC_PAD_BYTES

// Value sizes of the metadata types openvdb::initialize() registers with a
// fixed size (TypedMetadata<T>::readValue reads sizeof(T)).
int FixedValueBytes(const std::string& type) {
  static const std::map<std::string, int> kBytes = {
      {"bool", 1},   {"float", 4},  {"double", 8}, {"int32", 4},  {"int64", 8},
      {"vec2i", 8},  {"vec2s", 8},  {"vec2d", 16}, {"vec3i", 12}, {"vec3s", 12},
      {"vec3d", 24}, {"vec4i", 16}, {"vec4s", 16}, {"vec4d", 32}, {"mat4s", 64},
      {"mat4d", 128}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? -1 : it->second;
}

class MetaWalk {
 public:
  MetaWalk(VdbByteReader& r, const std::string& whose) : r_(r), whose_(whose) {}

  [[noreturn]] void Fail(const std::string& what) {
    throw FormatError(r_.path(), fmt::format("corrupt VDB file: {} metadata {}", whose_, what));
  }

  // io::DelayedLoadMetadata::readValue: leaf count, then a mask byte and a
  // compressed size (int64) per leaf, each table raw or as one blosc chunk.
  std::uint32_t DelayedLoad(const std::string& name, std::uint32_t declared) {
    const std::int64_t start = r_.pos();
    limit_ = start + declared;
    const auto count = r_.Value<std::uint32_t>("delayed-load count");
    Table(name, count, 1, r_.Value<std::uint32_t>("delayed-load mask size"));
    const auto sizes = r_.Value<std::uint32_t>("delayed-load sizes size");
    if (sizes != kNoCompressedSizes) Table(name, count, 8, sizes);
    const std::int64_t used = r_.pos() - start;
    if (used > declared)
      Fail(fmt::format("'{}' holds {} bytes but declares {}", name, used, declared));
    r_.Skip(declared - used, "delayed-load padding");  // OpenVDB discards the rest too
    return count;
  }

 private:
  void Table(const std::string& name, std::uint32_t count, int entry_bytes, std::uint32_t bytes) {
    const std::int64_t expected = std::int64_t{count} * entry_bytes;
    const std::int64_t stored = bytes == 0 ? expected : bytes;
    if (stored > limit_ - r_.pos())
      Fail(fmt::format("'{}': a table of {} entries ({} bytes) at offset {} runs past the entry's "
                       "declared size", name, count, stored, r_.pos()));
    if (bytes == 0) {
      r_.Skip(expected, "delayed-load table");
      return;
    }
    const std::int64_t at = r_.pos();
    if (bytes < kBloscHeaderBytes)
      Fail(fmt::format("'{}': blosc chunk of {} bytes at offset {} is shorter than its header",
                       name, bytes, at));
    r_.Require(bytes, "delayed-load blosc chunk");
    const auto [nbytes, cbytes] = r_.BloscHeader("delayed-load blosc header");
    // OpenVDB's bloscCompress pads inputs under 128 bytes to 128; the reader
    // allocates what the header claims, so nothing else is accepted.
    const bool padded = expected < kBloscPadBytes && nbytes == kBloscPadBytes;
    if (cbytes != bytes || (nbytes != expected && !padded))
      Fail(fmt::format("'{}': the blosc chunk at offset {} ({} bytes) claims {} compressed and {} "
                       "uncompressed bytes; expected {} and {} ({} entries)", name, at, bytes,
                       cbytes, nbytes, bytes, expected, count));
    r_.Skip(bytes - kBloscHeaderBytes, "delayed-load blosc chunk");
  }

  VdbByteReader& r_;
  const std::string& whose_;
  std::int64_t limit_ = 0;  // where the delayed-load entry ends
};

}  // namespace

void CheckVdbMetaMap(VdbByteReader& r, const std::string& kind, const std::string& whose,
                     VdbMetaInfo* info) {
  MetaWalk walk(r, whose);
  const auto num_meta = r.Value<std::int32_t>((kind + " metadata count").c_str());
  if (num_meta < 0 || num_meta > (1 << 20)) walk.Fail(fmt::format("count {}", num_meta));
  const std::string name_what = kind + " metadata name", type_what = kind + " metadata type",
                    size_what = kind + " metadata size", value_what = kind + " metadata value";
  for (std::int32_t i = 0; i < num_meta; ++i) {
    const std::string name = r.String(name_what.c_str());
    const std::string type = r.String(type_what.c_str());
    const auto declared = r.Value<std::uint32_t>(size_what.c_str());
    if (type == "__delayedload") {
      if (declared == 0) continue;  // an empty table reads nothing
      const std::uint32_t count = walk.DelayedLoad(name, declared);
      if (name == "file_delayed_load") info->delayed_load_count = count;
      continue;
    }
    const int fixed = FixedValueBytes(type);
    if (fixed >= 0 && declared != static_cast<std::uint32_t>(fixed))
      walk.Fail(fmt::format("'{}' of type {} declares {} bytes; the type has {}", name, type,
                            declared, fixed));
    if (type == "bool") {
      const auto b = r.Value<std::uint8_t>(value_what.c_str());
      if (b > 1) walk.Fail(fmt::format("'{}' is a bool of value {} (not 0 or 1)", name, b));
      if (name == "is_saved_as_half_float") info->save_float_as_half = b == 1;
      continue;
    }
    if (name == "is_saved_as_half_float")
      walk.Fail(fmt::format("'is_saved_as_half_float' has type {}, not bool", type));
    r.Skip(declared, value_what.c_str());  // strings and unknown types: the declared size
  }
}

}  // namespace semrec
