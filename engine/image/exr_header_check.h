// Walks an OpenEXR file's header(s) before OpenEXR parses them. Internal to
// engine/image (exr_io.cc calls it before every read).
//
// Why: OpenEXR 3.1 trusts sizes inside its headers. It allocates and clears
// an attribute of unknown type at the size it reads (a fuzzed file asked for
// 2 GB), allocates each string of a stringvector at its own length however
// small the attribute (1.75 GB from a 312-byte file), a preview at width x
// height, and reads attributes of known types at their type's size whatever
// size the file declares (the two parsers would then diverge).
//
//   CheckExrHeaders(path);   // FormatError naming the file, byte and value
//   Imf::InputFile file(path.c_str());
#pragma once

#include <filesystem>

namespace semrec {

// Magic, version, then for each part the attributes (name, type, int32
// size, value) up to an empty name: every size within the file, known
// fixed-size types at their size, stringvector, preview, floatvector and
// chlist values walked inside their declared size.
void CheckExrHeaders(const std::filesystem::path& path);

}  // namespace semrec
