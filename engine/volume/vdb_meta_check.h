// The metadata part of CheckVdbFileStructure: a MetaMap (the file's or a
// grid's) walked as OpenVDB 10's MetaMap::readMeta reads it. Internal to
// engine/volume.
//
// Why: each typed value is read at its type's size whatever size the file
// declares, so a wrong declared size would make OpenVDB and this walk read
// different bytes from there on; a bool is loaded straight into a bool; the
// delayed-load table ("__delayedload", written into every grid) allocates
// from counts and blosc headers in the file.
//
//   VdbMetaInfo info;
//   CheckVdbMetaMap(r, "grid", "grid 'labels'", &info);
//   if (info.save_float_as_half) ...
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace semrec {

class VdbByteReader;

// What the tree walk needs from a grid's metadata.
struct VdbMetaInfo {
  // "is_saved_as_half_float": OpenVDB reads floats as halves when it is true.
  std::optional<bool> save_float_as_half;
  // Entries of the "file_delayed_load" table: OpenVDB writes one per leaf.
  std::optional<std::uint32_t> delayed_load_count;
};

// `kind` ("file", "grid") starts every message; `whose` names the owner.
void CheckVdbMetaMap(VdbByteReader& r, const std::string& kind, const std::string& whose,
                     VdbMetaInfo* info);

}  // namespace semrec
