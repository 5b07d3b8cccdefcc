// Structural check of a .vdb file before OpenVDB parses it. OpenVDB trusts
// the sizes it reads: a truncated file can make it allocate gigabytes or spin
// for minutes, and a file cut inside its last grid can load without error.
// This walks the header, the file metadata, the grid descriptors and each
// grid whole with bounds-checked reads: its header (compression, metadata,
// transform) — OpenVDB allocates every string and metadata value at the size
// it reads (a fuzzed file asked for 2 x 1.7 GB) — then its tree topology and
// leaf buffers, checking each compressed chunk against the node it fills
// (vdb_tree_check.h: OpenVDB 10 overruns its buffer otherwise). Every grid
// must end exactly at its end position, the last one at the file's end.
//
//   CheckVdbFileStructure(path);   // throws FormatError naming path
//   StampContentUuid(tmp);          // after writing: content-derived file UUID
//   openvdb::io::File file(path.string());  file.open(false);  ...
#pragma once

#include <filesystem>

namespace semrec {

// Throws IoError when the file cannot be read, FormatError (naming the file
// and the offending offset/value) when its structure is broken, when a grid
// is of a type or transform semrec never writes, or when the file's format
// version is not 222..224 (OpenVDB 10 would read a newer one as 224).
void CheckVdbFileStructure(const std::filesystem::path& path);

// Replaces the random UUID OpenVDB writes into every file header by a
// name-based (SHA-1) UUID of the file's bytes, so that equal content gives
// equal files (semrec's determinism) and different content different UUIDs.
// InvariantError when the header does not hold a UUID where expected.
void StampContentUuid(const std::filesystem::path& file);

}  // namespace semrec
