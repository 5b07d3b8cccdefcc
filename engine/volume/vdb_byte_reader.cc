#include "engine/volume/vdb_byte_reader.h"

#include <cstring>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {

VdbByteReader::VdbByteReader(const std::filesystem::path& path)
    : path_(path), in_(path, std::ios::binary) {
  if (!in_) throw IoError(path, "cannot open for reading");
  in_.seekg(0, std::ios::end);
  size_ = static_cast<std::int64_t>(in_.tellg());
  end_ = size_;
  in_.seekg(0);
}

void VdbByteReader::Read(void* out, std::int64_t n, const char* what) {
  Require(n, what);
  const std::int64_t at = pos();
  in_.read(static_cast<char*>(out), n);
  if (!in_) throw IoError(path_, fmt::format("read failed at offset {}", at));
  pos_ += n;
}

void VdbByteReader::Skip(std::int64_t n, const char* what) {
  Require(n, what);
  // Short skips (chunks, masks) stay inside the stream's buffer; a seek
  // would drop it and the tree walk would read the file twice over.
  if (n < (1 << 16)) {
    in_.ignore(n);
  } else {
    in_.seekg(pos_ + n);
  }
  pos_ += n;
}

std::string VdbByteReader::String(const char* what) {
  const auto n = Value<std::uint32_t>(what);
  if (n > kMaxStringBytes)
    throw FormatError(path_, fmt::format("corrupt VDB file: {} claims {} bytes", what, n));
  Require(n, what);
  std::string s(n, '\0');
  Read(s.data(), n, what);
  return s;
}

void VdbByteReader::Require(std::int64_t n, const char* what) {
  const std::int64_t at = pos();
  if (at < 0 || n < 0 || n > end_ - at)
    throw FormatError(path_, fmt::format("truncated or corrupt VDB file: {} ({} bytes) at offset "
                                         "{} runs past {} ({} bytes)", what, n, at, end_name_,
                                         end_));
}

VdbByteReader::BloscSizes VdbByteReader::BloscHeader(const char* what) {
  unsigned char h[kBloscHeaderBytes];
  Read(h, kBloscHeaderBytes, what);
  BloscSizes sizes;
  std::memcpy(&sizes.uncompressed, &h[4], 4);
  std::memcpy(&sizes.compressed, &h[12], 4);
  return sizes;
}

void VdbByteReader::Seek(std::int64_t at, const char* what) {
  if (at < 0 || at > size_)
    throw FormatError(path_, fmt::format("corrupt VDB file: {} offset {} is outside the file "
                                         "({} bytes)", what, at, size_));
  in_.seekg(at);
  pos_ = at;
}

}  // namespace semrec
