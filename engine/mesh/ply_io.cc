#include "engine/mesh/ply_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"

namespace semrec {
namespace {

// ---------------------------------------------------------------- writing

template <typename T>
void Put(std::string& out, T value) {
  static_assert(std::endian::native == std::endian::little, "PLY writer assumes little-endian");
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void PutLabel(std::string& out, int label, bool wide) {
  if (wide)
    Put(out, static_cast<std::uint16_t>(label));
  else
    Put(out, static_cast<std::uint8_t>(label));
}

// ---------------------------------------------------------------- reading

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ParseType(const std::string& name, Type* type) {
  static const std::pair<const char*, Type> kTypes[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},      {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},   {"short", Type::kInt16},    {"int16", Type::kInt16},
      {"ushort", Type::kUint16}, {"uint16", Type::kUint16},  {"int", Type::kInt32},
      {"int32", Type::kInt32},   {"uint", Type::kUint32},    {"uint32", Type::kUint32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [n, t] : kTypes)
    if (name == n) {
      *type = t;
      return true;
    }
  return false;
}

int TypeSize(Type t) {
  switch (t) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
  }
  return 1;
}

bool IsFloat(Type t) { return t == Type::kFloat32 || t == Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
  int Find(const std::string& n) const {
    for (size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

// Reads scalars from the body in either encoding.
class Body {
 public:
  Body(const std::filesystem::path& path, const std::string& data, size_t start, Format format)
      : path_(path), data_(data), pos_(start), format_(format) {}

  size_t remaining() const { return data_.size() - pos_; }
  Format format() const { return format_; }

  double Read(Type type, const std::string& where) {
    if (format_ == Format::kAscii) return ReadAscii(type, where);
    const int n = TypeSize(type);
    if (remaining() < static_cast<size_t>(n))
      throw FormatError(path_, fmt::format("truncated PLY: data ends in {}", where));
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, static_cast<size_t>(n));
    pos_ += static_cast<size_t>(n);
    if ((format_ == Format::kBinaryBig) != (std::endian::native == std::endian::big))
      std::reverse(b, b + n);
    switch (type) {
      case Type::kInt8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case Type::kUint8: return b[0];
      case Type::kInt16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kUint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case Type::kInt32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kUint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
      case Type::kFloat64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

 private:
  double ReadAscii(Type type, const std::string& where) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    const size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (start == pos_) throw FormatError(path_, fmt::format("truncated PLY: data ends in {}", where));
    const std::string token = data_.substr(start, pos_ - start);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size())
      throw FormatError(path_, fmt::format("PLY {}: '{}' is not a number", where, token));
    if (!IsFloat(type) && v != std::floor(v))
      throw FormatError(path_, fmt::format("PLY {}: '{}' is not an integer", where, token));
    return v;
  }

  const std::filesystem::path& path_;
  const std::string& data_;
  size_t pos_;
  Format format_;
};

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  size_t body_start = 0;
};

Header ParseHeader(const std::filesystem::path& path, const std::string& data) {
  if (data.compare(0, 4, "ply\n") != 0 && data.compare(0, 5, "ply\r\n") != 0)
    throw FormatError(path, "not a PLY file (first line is not 'ply')");
  Header header;
  size_t pos = 0;
  bool have_format = false;
  int line_no = 0;
  while (true) {
    const size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) throw FormatError(path, "PLY header has no 'end_header' line");
    std::string line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (line_no == 1 || key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "end_header") break;
    if (key == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii") header.format = Format::kAscii;
      else if (name == "binary_little_endian") header.format = Format::kBinaryLittle;
      else if (name == "binary_big_endian") header.format = Format::kBinaryBig;
      else throw FormatError(path, fmt::format("PLY header line {}: unknown format '{}'", line_no, name));
      if (version != "1.0")
        throw FormatError(path, fmt::format("PLY header line {}: unsupported version '{}'", line_no, version));
      have_format = true;
    } else if (key == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || !words || count < 0)
        throw FormatError(path, fmt::format("PLY header line {}: bad element line '{}'", line_no, line));
      e.count = count;
      header.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header.elements.empty())
        throw FormatError(path, fmt::format("PLY header line {}: property before any element", line_no));
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!ParseType(count_type, &p.count_type) || !ParseType(item_type, &p.type) ||
            IsFloat(p.count_type))
          throw FormatError(path, fmt::format("PLY header line {}: bad list types in '{}'", line_no, line));
      } else {
        words >> p.name;
        if (!ParseType(type, &p.type))
          throw FormatError(path, fmt::format("PLY header line {}: unknown type '{}'", line_no, type));
      }
      if (p.name.empty())
        throw FormatError(path, fmt::format("PLY header line {}: property without a name", line_no));
      header.elements.back().properties.push_back(p);
    } else {
      throw FormatError(path, fmt::format("PLY header line {}: unknown keyword '{}'", line_no, key));
    }
  }
  if (!have_format) throw FormatError(path, "PLY header has no 'format' line");
  header.body_start = pos;
  return header;
}

int ToLabel(const std::filesystem::path& path, double v, const std::string& where) {
  if (!(v >= 0 && v <= 1e9))
    throw FormatError(path, fmt::format("PLY {}: label {} is negative or too large", where, v));
  return static_cast<int>(v);
}

std::uint8_t ToColor(double v, Type type) {
  if (IsFloat(type)) v *= 255.0;
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

}  // namespace

void WritePly(const std::filesystem::path& path, const TriMesh& mesh) {
  std::string why;
  if (!mesh.Check(&why)) throw ValueError(fmt::format("cannot write {}: {}", path.string(), why));
  int max_label = 0;
  for (const auto* labels : {&mesh.vertex_labels, &mesh.face_labels, &mesh.face_other_labels})
    for (int l : *labels) max_label = std::max(max_label, l);
  if (max_label > 65535)
    throw ValueError(fmt::format("cannot write {}: label {} exceeds 65535", path.string(), max_label));
  const bool wide = max_label > 255;
  const char* label_type = wide ? "ushort" : "uchar";

  std::string out = "ply\nformat binary_little_endian 1.0\ncomment written by semrec\n";
  out += fmt::format("element vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
                     mesh.vertices.size());
  if (!mesh.vertex_labels.empty()) out += fmt::format("property {} label\n", label_type);
  if (!mesh.vertex_colors.empty())
    out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += fmt::format("element face {}\nproperty list uchar int vertex_indices\n", mesh.triangles.size());
  if (!mesh.face_labels.empty()) out += fmt::format("property {} label\n", label_type);
  if (!mesh.face_other_labels.empty()) out += fmt::format("property {} other_label\n", label_type);
  out += "end_header\n";
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (int c = 0; c < 3; ++c) Put(out, mesh.vertices[v][c]);
    if (!mesh.vertex_labels.empty()) PutLabel(out, mesh.vertex_labels[v], wide);
    if (!mesh.vertex_colors.empty())
      for (int c = 0; c < 3; ++c) Put(out, mesh.vertex_colors[v][static_cast<size_t>(c)]);
  }
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    Put(out, std::uint8_t{3});
    for (int c = 0; c < 3; ++c) Put(out, static_cast<std::int32_t>(mesh.triangles[f][c]));
    if (!mesh.face_labels.empty()) PutLabel(out, mesh.face_labels[f], wide);
    if (!mesh.face_other_labels.empty()) PutLabel(out, mesh.face_other_labels[f], wide);
  }
  WriteTextFileAtomically(path, out);
}

TriMesh ReadPly(const std::filesystem::path& path) {
  const std::string data = ReadFileToString(path);
  const Header header = ParseHeader(path, data);
  Body body(path, data, header.body_start, header.format);
  TriMesh mesh;
  bool have_vertices = false, have_faces = false;
  for (const Element& e : header.elements) {
    // Each record takes at least one byte (binary) or two characters (ascii):
    // reject absurd counts before allocating for them.
    size_t min_record = 0;
    for (const auto& p : e.properties) min_record += static_cast<size_t>(TypeSize(p.is_list ? p.count_type : p.type));
    if (header.format == Format::kAscii) min_record = 2 * e.properties.size();
    if (min_record > 0 && static_cast<std::uint64_t>(e.count) > body.remaining() / min_record)
      throw FormatError(path, fmt::format("truncated PLY: element '{}' declares {} records, the file "
                                          "holds at most {}", e.name, e.count, body.remaining() / min_record));
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    const int ix = e.Find("x"), iy = e.Find("y"), iz = e.Find("z"), ilabel = e.Find("label");
    const int ired = e.Find("red"), igreen = e.Find("green"), iblue = e.Find("blue");
    const int iother = e.Find("other_label");
    int iindices = e.Find("vertex_indices");
    if (iindices < 0) iindices = e.Find("vertex_index");
    // A second vertex or face element would be read with its own properties
    // into arrays sized for the first (a fuzzer found colours indexed at -1).
    if ((is_vertex && have_vertices) || (is_face && have_faces))
      throw FormatError(path, fmt::format("PLY declares a second '{}' element; one is supported", e.name));
    have_faces = have_faces || is_face;
    if (is_vertex) {
      if (ix < 0 || iy < 0 || iz < 0) throw FormatError(path, "PLY vertex element lacks x, y or z");
      have_vertices = true;
      mesh.vertices.resize(static_cast<size_t>(e.count));
      if (ilabel >= 0) mesh.vertex_labels.resize(static_cast<size_t>(e.count));
      if (ired >= 0 && igreen >= 0 && iblue >= 0) mesh.vertex_colors.resize(static_cast<size_t>(e.count));
    }
    if (is_face && (iindices < 0 || !e.properties[static_cast<size_t>(iindices)].is_list))
      throw FormatError(path, "PLY face element lacks the list property vertex_indices");
    std::vector<double> values(e.properties.size());
    std::vector<int> corners;
    for (std::int64_t r = 0; r < e.count; ++r) {
      const std::string where = fmt::format("element '{}' record {}", e.name, r);
      for (size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        if (!prop.is_list) {
          values[p] = body.Read(prop.type, where);
          continue;
        }
        const double n = body.Read(prop.count_type, where);
        if (n < 0 || n > 1e6) throw FormatError(path, fmt::format("PLY {}: list of {} items", where, n));
        const bool keep = is_face && static_cast<int>(p) == iindices;
        if (keep) corners.clear();
        for (int k = 0; k < static_cast<int>(n); ++k) {
          const double v = body.Read(prop.type, where);
          if (keep) corners.push_back(static_cast<int>(std::clamp(v, -1.0, 2e9)));
        }
      }
      if (is_vertex) {
        auto& v = mesh.vertices[static_cast<size_t>(r)];
        v = {values[static_cast<size_t>(ix)], values[static_cast<size_t>(iy)], values[static_cast<size_t>(iz)]};
        if (!v.allFinite())
          throw FormatError(path, fmt::format("PLY vertex {} is not finite ({}, {}, {})", r, v.x(), v.y(), v.z()));
        if (!mesh.vertex_labels.empty())
          mesh.vertex_labels[static_cast<size_t>(r)] = ToLabel(path, values[static_cast<size_t>(ilabel)], where);
        if (!mesh.vertex_colors.empty())
          for (int c = 0; c < 3; ++c) {
            const int idx = c == 0 ? ired : c == 1 ? igreen : iblue;
            mesh.vertex_colors[static_cast<size_t>(r)][static_cast<size_t>(c)] =
                ToColor(values[static_cast<size_t>(idx)], e.properties[static_cast<size_t>(idx)].type);
          }
      } else if (is_face) {
        if (corners.size() < 3)
          throw FormatError(path, fmt::format("PLY face {} has {} corners, needs >= 3", r, corners.size()));
        for (int c : corners)
          if (c < 0 || static_cast<size_t>(c) >= mesh.vertices.size())
            throw FormatError(path, fmt::format("PLY face {} uses vertex {}, the file has {} vertices",
                                                r, c, mesh.vertices.size()));
        const int label = ilabel >= 0 ? ToLabel(path, values[static_cast<size_t>(ilabel)], where) : -1;
        const int other = iother >= 0 ? ToLabel(path, values[static_cast<size_t>(iother)], where) : -1;
        for (size_t k = 1; k + 1 < corners.size(); ++k) {
          mesh.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
          if (label >= 0) mesh.face_labels.push_back(label);
          if (other >= 0) mesh.face_other_labels.push_back(other);
        }
      }
    }
  }
  if (!have_vertices) throw FormatError(path, "PLY file has no vertex element");
  return mesh;
}

}  // namespace semrec
