// The second half of CheckVdbFileStructure: one grid's transform, tree
// topology and leaf buffers, walked as OpenVDB 10 reads them (Archive::
// readGrid, RootNode/InternalNode/LeafNode::readTopology and readBuffers,
// io::readCompressedValues) but only checking sizes. Internal to engine/volume.
//
// Why: OpenVDB 10's bloscFromStream reads an uncompressed chunk of the size
// the file gives into a buffer sized for the node before comparing the two
// (a fuzzed object prior wrote 496 bytes past a heap buffer), hands blosc a
// compressed chunk whose own header may claim more bytes than were read, and
// loads tile flags straight into a bool. Every chunk's size is checked here
// against the values the node holds, and blosc headers against the chunk.
//
//   r.Seek(transform_pos, "transform");
//   CheckVdbGridTree(r, {name, type, compression, block_pos, end_pos}, meta, map_type);
#pragma once

#include <cstdint>
#include <string>

namespace semrec {

class VdbByteReader;
struct VdbMetaInfo;

struct VdbGridLayout {
  std::string name;           // for messages
  std::string type;           // the descriptor's type, e.g. Tree_float_5_4_3[_HalfFloat]
  std::uint32_t compression;  // the grid's compression flags (io::COMPRESS_*)
  std::int64_t block_pos;     // where the topology ends and the leaf buffers begin
  std::int64_t end_pos;       // where the grid ends
};

// Walks from the reader's position (just after the transform's type name) to
// the grid's end. FormatError naming the grid, the offset and the value when
// a size disagrees, the grid's value type or transform is one semrec does not
// write, or the walk does not end exactly at the block and end positions.
// `meta` is what the grid's metadata said (half floats, delayed-load table).
void CheckVdbGridTree(VdbByteReader& r, const VdbGridLayout& grid, const VdbMetaInfo& meta,
                      const std::string& map_type);

}  // namespace semrec
