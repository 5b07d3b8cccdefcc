// Helpers of the file readers (the dataset readers, mvs/sfm/match_list): strict number parsing, line
// splitting and a bounds-checked little-endian byte reader, all raising
// FormatError that names the file and where in it the problem is.
//
//   ByteReader in(path, ReadFileToString(path));
//   std::uint64_t n = in.Read<std::uint64_t>("number of cameras");
//   TextLine line{path, 12, "1 PINHOLE 640 480 500 500 320 240"};
//   double f = line.Double(line.tokens[4], "fx");
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "engine/core/errors.h"

namespace semrec::detail {

std::string_view Trim(std::string_view s);
std::vector<std::string_view> SplitWhitespace(std::string_view s);
// Splits a whole file into lines (LF or CRLF); the last line may lack a newline.
std::vector<std::string_view> SplitLines(std::string_view text);

// One line of a text file, for error messages that name file and line.
struct TextLine {
  std::filesystem::path path;
  size_t number = 0;  // 1-based
  std::string_view text;
  std::vector<std::string_view> tokens;

  TextLine(std::filesystem::path p, size_t n, std::string_view t);
  [[noreturn]] void Fail(const std::string& what) const;
  // A finite double; `what` names the field.
  double Double(std::string_view token, std::string_view what) const;
  std::uint64_t Unsigned(std::string_view token, std::string_view what,
                         std::uint64_t max = UINT64_MAX) const;
  std::int64_t Signed(std::string_view token, std::string_view what) const;
  // Throws unless the line has at least `n` tokens.
  void RequireTokens(size_t n, std::string_view what) const;
};

// Little-endian binary reader with bounds checks.
class ByteReader {
 public:
  ByteReader(std::filesystem::path path, std::string bytes)
      : path_(std::move(path)), bytes_(std::move(bytes)) {}

  template <typename T>
  T Read(std::string_view what) {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T), what);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) value = Swap(value);
    pos_ += sizeof(T);
    return value;
  }
  double ReadFiniteDouble(std::string_view what);
  // Bytes up to a '\0', which is consumed.
  std::string ReadCString(std::string_view what);
  // Throws when fewer than `n` bytes remain.
  void Need(size_t n, std::string_view what) const;
  // Throws when `count` records of at least `min_record_bytes` cannot fit.
  void CheckCount(std::uint64_t count, size_t min_record_bytes, std::string_view what) const;
  // Throws unless every byte was consumed.
  void ExpectEnd() const;
  [[noreturn]] void Fail(const std::string& what) const;
  size_t position() const { return pos_; }
  size_t remaining() const { return bytes_.size() - pos_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  template <typename T>
  static T Swap(T value) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&value, b, sizeof(T));
    return value;
  }

  std::filesystem::path path_;
  std::string bytes_;
  size_t pos_ = 0;
};

// Appends `value` to `out` in little-endian byte order.
template <typename T>
void AppendLittleEndian(std::string* out, T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out->append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace semrec::detail
