// Bounded little-endian reads over a .vdb file, for the structure checks
// (vdb_file_check.cc, vdb_tree_check.cc). Internal to engine/volume.
//
//   VdbByteReader r(path);
//   const auto n = r.Value<std::uint32_t>("grid count");   // FormatError past the end
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace semrec {

class VdbByteReader {
 public:
  // Strings OpenVDB allocates at the size it reads are refused above this.
  static constexpr std::uint32_t kMaxStringBytes = 1u << 28;

  explicit VdbByteReader(const std::filesystem::path& path);
  const std::filesystem::path& path() const { return path_; }
  std::int64_t size() const { return size_; }
  // Kept here: tellg() costs a system call per read.
  std::int64_t pos() const { return pos_; }

  // Reads may not pass `end`: the file's end, or the end of the part being
  // walked (a grid's header ends at its block position, its tree at its end).
  void set_end(std::int64_t end, const char* end_name) {
    end_ = end;
    end_name_ = end_name;
  }
  void reset_end() { set_end(size_, "the end"); }

  // Each names `what` in its FormatError.
  void Read(void* out, std::int64_t n, const char* what);
  template <typename T>
  T Value(const char* what) {
    T v;
    Read(&v, sizeof(T), what);
    return v;
  }
  void Skip(std::int64_t n, const char* what);
  // A uint32-size-prefixed string; sizes above kMaxStringBytes are refused
  // before anything is allocated.
  std::string String(const char* what);
  // FormatError unless n more bytes lie before the current end.
  void Require(std::int64_t n, const char* what);
  // The sizes in a blosc chunk's 16-byte header (c-blosc 1 trusts both):
  // reads the header, FormatError when fewer than 16 bytes are left.
  struct BloscSizes {
    std::uint32_t uncompressed;  // nbytes, at +4
    std::uint32_t compressed;    // cbytes, at +12: the whole chunk, header included
  };
  static constexpr int kBloscHeaderBytes = 16;  // BLOSC_MIN_HEADER_LENGTH
  BloscSizes BloscHeader(const char* what);
  // Absolute seek; FormatError outside the file.
  void Seek(std::int64_t at, const char* what);

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::int64_t size_ = 0;
  std::int64_t pos_ = 0;
  std::int64_t end_ = 0;
  const char* end_name_ = "the end";
};

}  // namespace semrec
