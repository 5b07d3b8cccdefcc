#include "engine/volume/vdb_file_check.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include <boost/uuid/name_generator_sha1.hpp>
#include <boost/uuid/string_generator.hpp>
#include <boost/uuid/uuid_io.hpp>
#include <fmt/format.h>
#include <openvdb/version.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/volume/vdb_byte_reader.h"
#include "engine/volume/vdb_meta_check.h"
#include "engine/volume/vdb_tree_check.h"

namespace semrec {
namespace {

constexpr std::int64_t kVdbMagic = 0x56444220;
constexpr std::uint32_t kFirstCheckedVersion = 222;  // per-grid compression
constexpr std::uint32_t kLastCheckedVersion = 224;

// OpenVDB stamps every file with a random UUID (Archive::writeHeader; no API
// sets it), so equal volumes would give different bytes. The header is: magic
// (int64), file version, library major, minor (uint32 each), grid-offsets flag
// (char), then the UUID as 36 ASCII characters at byte 21. We replace it with
// a name-based (version 5, SHA-1) UUID of the file's bytes with that field
// blanked, so equal content gives equal files and different content different
// UUIDs (what OpenVDB uses the UUID for: telling files apart).
constexpr size_t kUuidOffset = 8 + 3 * 4 + 1;
constexpr size_t kUuidSize = 36;

bool LooksLikeUuid(std::string_view s) {
  if (s.size() != kUuidSize) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    const bool dash = i == 8 || i == 13 || i == 18 || i == 23;
    if (dash ? s[i] != '-' : !std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  }
  return true;
}

// A grid from its position to its end: compression flags, metadata
// (vdb_meta_check.h), the transform's type name, then transform, topology and
// leaf buffers (vdb_tree_check.h).
void CheckGrid(VdbByteReader& r, VdbGridLayout grid, std::int64_t grid_pos) {
  r.Seek(grid_pos, "grid position");
  r.set_end(grid.block_pos, "its grid's block position");
  grid.compression = r.Value<std::uint32_t>("grid compression flags");
  VdbMetaInfo meta;
  CheckVdbMetaMap(r, "grid", fmt::format("grid '{}'", grid.name), &meta);
  const std::string map_type = r.String("grid transform type");
  CheckVdbGridTree(r, grid, meta, map_type);
}

}  // namespace

void CheckVdbFileStructure(const std::filesystem::path& path) {
  VdbByteReader r(path);
  if (r.size() < 8 || r.Value<std::int64_t>("magic number") != kVdbMagic)
    throw FormatError(path, "not a VDB file (bad magic number)");
  const auto version = r.Value<std::uint32_t>("file version");
  if (version < kFirstCheckedVersion)
    throw FormatError(path, fmt::format("VDB file version {} is older than semrec volumes ({})",
                                        version, kFirstCheckedVersion));
  // OpenVDB 10 reads a newer version as its own (with a warning), so a
  // version bump alone must not skip the walk.
  if (version > kLastCheckedVersion)
    throw FormatError(path, fmt::format("VDB file version {} is newer than OpenVDB 10's ({})",
                                        version, kLastCheckedVersion));
  r.Value<std::uint32_t>("library major version");
  r.Value<std::uint32_t>("library minor version");
  const char has_offsets = r.Value<char>("grid offsets flag");
  // OpenVDB parses the UUID with boost's operator>>, which skips whitespace:
  // anything but 36 UUID characters would move its position, not ours.
  std::string uuid(kUuidSize, '\0');
  r.Read(uuid.data(), kUuidSize, "uuid");
  if (!LooksLikeUuid(uuid))
    throw FormatError(path, "corrupt VDB file: the header's UUID (byte 21) is not 36 UUID characters");
  VdbMetaInfo file_meta;
  CheckVdbMetaMap(r, "file", "file", &file_meta);
  const auto num_grids = r.Value<std::int32_t>("grid count");
  if (num_grids < 0 || num_grids > (1 << 20))
    throw FormatError(path, fmt::format("corrupt VDB file: grid count {}", num_grids));
  // Without offsets OpenVDB reads the grids in sequence and nothing bounds
  // them; io::File (every semrec writer) always writes offsets.
  if (!has_offsets)
    throw FormatError(path, "VDB file without grid offsets (not written by OpenVDB's io::File)");
  std::int64_t end = r.pos();
  for (std::int32_t g = 0; g < num_grids; ++g) {
    const std::string name = r.String("grid name");
    const std::string type = r.String("grid type");
    // An instance shares another grid's tree and stores none; semrec never writes one.
    if (!r.String("grid instance parent").empty())
      throw FormatError(path, fmt::format("VDB grid '{}' is an instance of another grid (semrec "
                                          "volumes store every tree)", name));
    const auto grid_pos = r.Value<std::int64_t>("grid position");
    const auto block_pos = r.Value<std::int64_t>("grid block position");
    end = r.Value<std::int64_t>("grid end position");
    if (!(grid_pos <= block_pos && block_pos <= end && end <= r.size()))
      throw FormatError(path, fmt::format("truncated or corrupt VDB file: grid '{}' spans bytes "
                                          "[{}, {}) of a {}-byte file", name, grid_pos, end,
                                          r.size()));
    CheckGrid(r, {name, type, 0, block_pos, end}, grid_pos);
    r.Seek(end, "grid end");  // the next descriptor follows its grid
  }
  if (end != r.size())
    throw FormatError(path, fmt::format("corrupt VDB file: grids end at byte {}, file has {}", end,
                                        r.size()));
}

void StampContentUuid(const std::filesystem::path& file) {
  std::string bytes = ReadFileToString(file);
  std::int64_t magic = 0;
  if (bytes.size() >= sizeof(magic)) std::memcpy(&magic, bytes.data(), sizeof(magic));
  if (bytes.size() < kUuidOffset + kUuidSize || magic != openvdb::OPENVDB_MAGIC ||
      !LooksLikeUuid(std::string_view(bytes).substr(kUuidOffset, kUuidSize)))
    throw InvariantError(fmt::format("{}: the OpenVDB header does not hold a UUID at byte {} "
                                     "(header layout changed?)", file.string(), kUuidOffset));
  bytes.replace(kUuidOffset, kUuidSize, kUuidSize, '0');
  // A fixed namespace for semrec volume files (itself a random UUID).
  const boost::uuids::uuid ns =
      boost::uuids::string_generator()("6f1c2b9e-5d4a-4c1e-9a57-2f3e8b7d0c41");
  const std::string uuid = boost::uuids::to_string(
      boost::uuids::name_generator_sha1(ns)(bytes.data(), bytes.size()));
  std::fstream out(file, std::ios::in | std::ios::out | std::ios::binary);
  out.seekp(static_cast<std::streamoff>(kUuidOffset));
  out.write(uuid.data(), static_cast<std::streamsize>(uuid.size()));
  out.close();
  if (!out) throw IoError(file, "cannot rewrite the OpenVDB file UUID");
}

}  // namespace semrec
