#include "engine/image/exr_header_check.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include <fmt/format.h>

#include "engine/core/errors.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;

// Value sizes of OpenEXR's fixed-size attribute types (Xdr sizes of
// TypedAttribute<T>, OpenEXR 3.1).
int FixedValueBytes(const std::string& type) {
  static const std::map<std::string, int> kBytes = {
      {"box2i", 16},  {"box2f", 16},         {"chromaticities", 32}, {"compression", 1},
      {"deepImageState", 1}, {"double", 8},  {"envmap", 1},          {"float", 4},
      {"int", 4},     {"keycode", 28},       {"lineOrder", 1},       {"m33f", 36},
      {"m33d", 72},   {"m44f", 64},          {"m44d", 128},          {"rational", 8},
      {"tiledesc", 9}, {"timecode", 8},      {"v2i", 8},             {"v2f", 8},
      {"v2d", 16},    {"v3i", 12},           {"v3f", 12},            {"v3d", 24}};
  const auto it = kBytes.find(type);
  return it == kBytes.end() ? -1 : it->second;
}

std::int32_t Int32At(const std::string& b, size_t at) {
  std::int32_t v;
  std::memcpy(&v, &b[at], 4);
  return v;
}

class HeaderWalk {
 public:
  explicit HeaderWalk(const fs::path& path)
      : path_(path), in_(path, std::ios::binary),
        size_(static_cast<std::int64_t>(fs::file_size(path))) {}

  void Run() {
    if (size_ < 8 || U32("magic number") != 20000630u)
      throw FormatError(path_, "not an OpenEXR file (bad magic number)");
    const bool multipart = (U32("version") & 0x1000u) != 0;
    for (int part = 0;; ++part) {
      int attributes = 0;
      std::string name;
      while (!(name = CString("attribute name")).empty()) {
        Attribute(name, CString("attribute type"));
        ++attributes;
      }
      // A multi-part file ends its list of headers with an empty one.
      if (!multipart || attributes == 0 || part > (1 << 16)) break;
      if (pos_ >= size_) throw FormatError(path_, "truncated OpenEXR file: headers run to the end");
    }
  }

 private:
  [[noreturn]] void Fail(const std::string& what) {
    throw FormatError(path_, fmt::format("corrupt OpenEXR header: {}", what));
  }

  std::uint32_t U32(const char* what) {
    std::uint32_t v = 0;
    if (!in_.read(reinterpret_cast<char*>(&v), 4))
      throw FormatError(path_, fmt::format("truncated OpenEXR header: {}", what));
    pos_ += 4;
    return v;
  }

  std::string CString(const char* what) {
    const std::int64_t at = pos_;
    std::string text;
    if (!std::getline(in_, text, '\0') || in_.eof() || text.size() > 255)
      Fail(fmt::format("{} at byte {} is not a short null-terminated string", what, at));
    pos_ += static_cast<std::int64_t>(text.size()) + 1;
    return text;
  }

  void Attribute(const std::string& name, const std::string& type) {
    const auto size = static_cast<std::int32_t>(U32("attribute size"));
    const std::int64_t at = pos_;
    if (size < 0 || size > size_ - at)
      Fail(fmt::format("attribute '{}' at byte {} claims {} bytes, the file has {} left", name,
                       at - 4, size, size_ - at));
    const int fixed = FixedValueBytes(type);
    if (fixed >= 0 && size != fixed)
      Fail(fmt::format("attribute '{}' of type {} at byte {} declares {} bytes; the type has {}",
                       name, type, at - 4, size, fixed));
    if (type == "stringvector" || type == "preview" || type == "chlist" || type == "floatvector") {
      std::string value(static_cast<size_t>(size), '\0');
      if (!in_.read(value.data(), size)) Fail(fmt::format("attribute '{}' is cut", name));
      pos_ += size;
      Value(name, type, value, at);
    } else {
      in_.seekg(size, std::ios::cur);
      pos_ += size;
    }
  }

  // The values whose own contents size what OpenEXR allocates or reads.
  void Value(const std::string& name, const std::string& type, const std::string& v,
             std::int64_t at) {
    const auto n = static_cast<std::int64_t>(v.size());
    if (type == "stringvector") {  // int32 length + bytes, until the size is used up
      for (std::int64_t i = 0; i < n;) {
        if (n - i < 4) Fail(fmt::format("stringvector '{}' at byte {} ends inside a length", name, at));
        const std::int32_t len = Int32At(v, static_cast<size_t>(i));
        i += 4;
        if (len < 0 || len > n - i)
          Fail(fmt::format("stringvector '{}' at byte {}: a string of {} bytes where {} are left",
                           name, at, len, n - i));
        i += len;
      }
    } else if (type == "preview") {  // width, height, then width x height RGBA bytes
      if (n < 8) Fail(fmt::format("preview '{}' at byte {} has no size", name, at));
      const auto w = static_cast<std::uint32_t>(Int32At(v, 0));
      const auto h = static_cast<std::uint32_t>(Int32At(v, 4));
      if (std::uint64_t{w} * h * 4 != static_cast<std::uint64_t>(n - 8))
        Fail(fmt::format("preview '{}' at byte {} is {}x{} but holds {} bytes of pixels", name, at,
                         w, h, n - 8));
    } else if (type == "floatvector") {
      if (n % 4 != 0) Fail(fmt::format("floatvector '{}' at byte {} has {} bytes", name, at, n));
    } else if (type == "chlist") {  // name, 16 bytes of fields; an empty name ends it
      std::int64_t i = 0;
      for (;;) {
        const auto end = v.find('\0', static_cast<size_t>(i));
        if (end == std::string::npos || static_cast<std::int64_t>(end) - i > 255)
          Fail(fmt::format("chlist '{}' at byte {}: a channel name is not terminated", name, at));
        if (static_cast<std::int64_t>(end) == i) {
          i += 1;
          break;
        }
        i = static_cast<std::int64_t>(end) + 1 + 16;
        if (i > n) Fail(fmt::format("chlist '{}' at byte {} ends inside a channel", name, at));
      }
      if (i != n)
        Fail(fmt::format("chlist '{}' at byte {} ends at {} of its {} bytes", name, at, i, n));
    }
  }

  fs::path path_;
  std::ifstream in_;
  std::int64_t size_;
  std::int64_t pos_ = 0;
};

}  // namespace

void CheckExrHeaders(const fs::path& path) {
  HeaderWalk walk(path);  // ReadExr has checked that the file opens
  walk.Run();
}

}  // namespace semrec
