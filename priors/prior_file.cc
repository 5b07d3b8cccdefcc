// JSON reader and writer of PriorSet (docs/formats.md, "Smoothness priors").
#include <set>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"
#include "priors/prior_set.h"

namespace semrec {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kFormat = "semrec.priors";

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

const json& Field(const json& j, const char* key, const fs::path& src, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw FormatError(src, fmt::format("{}: missing field '{}'", where, key));
  return j.at(key);
}

double Number(const json& j, const char* key, const fs::path& src, const std::string& where) {
  const json& v = Field(j, key, src, where);
  if (!v.is_number())
    throw FormatError(src, fmt::format("{}: field '{}' = {} must be a number", where, key, v.dump()));
  return v.get<double>();
}

Eigen::Vector3d Vector(const json& v, const fs::path& src, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
      !v[2].is_number())
    throw FormatError(src, fmt::format("{}: {} must be an array of 3 numbers", where, v.dump()));
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Eigen::Vector3d VectorField(const json& j, const char* key, const fs::path& src,
                            const std::string& where) {
  return Vector(Field(j, key, src, where), src, fmt::format("{}: field '{}'", where, key));
}

}  // namespace
WulffShape ShapeFromJson(const json& j, const fs::path& src, const std::string& where);
namespace {

WulffPrior PriorFromJson(const json& j, const fs::path& src, const std::string& where) {
  const json& list = Field(j, "summands", src, where);
  if (!list.is_array() || list.empty())
    throw FormatError(src, fmt::format("{}: 'summands' must be a non-empty array", where));
  WulffPrior prior;
  for (size_t k = 0; k < list.size(); ++k)
    prior.summands.push_back(ShapeFromJson(list[k], src, fmt::format("{} summand {}", where, k)));
  return prior;
}

json PriorToJson(const WulffPrior& prior) {
  json list = json::array();
  for (const auto& s : prior.summands) list.push_back(WulffShapeToJson(s));
  return list;
}

}  // namespace

json WulffShapeToJson(const WulffShape& s) {
  json j = {{"type", WulffKindName(s.kind())}};
  switch (s.kind()) {
    case WulffKind::kBall: j["radius"] = s.radius(); break;
    case WulffKind::kShiftedBall: j["center"] = Vec(s.center()); j["radius"] = s.radius(); break;
    case WulffKind::kDirectionFavoring:
      j["direction"] = Vec(s.direction()); j["radius"] = s.radius(); j["disc_radius"] = s.extent();
      break;
    case WulffKind::kOrthogonalFavoring:
      j["direction"] = Vec(s.direction()); j["radius"] = s.radius(); j["half_length"] = s.extent();
      break;
    case WulffKind::kBox: j["lo"] = Vec(s.lo()); j["hi"] = Vec(s.hi()); break;
    case WulffKind::kPolytope: {
      json n = json::array();
      for (const auto& v : s.polytope()->normals()) n.push_back(Vec(v));
      j["normals"] = n;
      j["offsets"] = s.polytope()->offsets();
      break;
    }
  }
  return j;
}

WulffShape WulffShapeFromJson(const json& j, const fs::path& src) {
  return ShapeFromJson(j, src, "shape");
}

WulffShape ShapeFromJson(const json& j, const fs::path& src, const std::string& where) {
  const json& type = Field(j, "type", src, where);
  if (!type.is_string())
    throw FormatError(src, fmt::format("{}: 'type' = {} must be a string", where, type.dump()));
  WulffKind kind;
  try {
    kind = WulffKindFromName(type.get<std::string>());
  } catch (const ValueError& e) {
    throw FormatError(src, fmt::format("{}: {}", where, e.what()));
  }
  WulffShape s = WulffShape::Ball(0);
  switch (kind) {
    case WulffKind::kBall: s = WulffShape::Ball(Number(j, "radius", src, where)); break;
    case WulffKind::kShiftedBall:
      s = WulffShape::ShiftedBall(VectorField(j, "center", src, where),
                                  Number(j, "radius", src, where));
      break;
    case WulffKind::kDirectionFavoring:
      s = WulffShape::DirectionFavoring(VectorField(j, "direction", src, where),
                                        Number(j, "radius", src, where),
                                        Number(j, "disc_radius", src, where));
      break;
    case WulffKind::kOrthogonalFavoring:
      s = WulffShape::OrthogonalFavoring(VectorField(j, "direction", src, where),
                                         Number(j, "radius", src, where),
                                         Number(j, "half_length", src, where));
      break;
    case WulffKind::kBox:
      s = WulffShape::Box(VectorField(j, "lo", src, where), VectorField(j, "hi", src, where));
      break;
    case WulffKind::kPolytope: {
      const json& n = Field(j, "normals", src, where);
      const json& d = Field(j, "offsets", src, where);
      if (!n.is_array() || !d.is_array())
        throw FormatError(src, where + ": polytope 'normals' and 'offsets' must be arrays");
      std::vector<Eigen::Vector3d> normals;
      std::vector<double> offsets;
      for (const auto& v : n) normals.push_back(Vector(v, src, where + ": polytope normal"));
      for (const auto& v : d) {
        if (!v.is_number())
          throw FormatError(src, fmt::format("{}: polytope offset {} must be a number", where, v.dump()));
        offsets.push_back(v.get<double>());
      }
      s = WulffShape::Polytope(std::move(normals), std::move(offsets));
      break;
    }
  }
  std::string why;
  if (!s.Check(&why)) throw FormatError(src, where + ": " + why);
  return s;
}

json PriorSetToJson(const PriorSet& priors) {
  json transitions = json::array();
  for (int i = 0; i < priors.num_labels(); ++i)
    for (int j = i + 1; j < priors.num_labels(); ++j)
      transitions.push_back({{"from", i}, {"to", j}, {"summands", PriorToJson(priors.Get(i, j))}});
  return {{"format", kFormat}, {"version", 1}, {"num_labels", priors.num_labels()},
          {"transitions", transitions}};
}

PriorSet PriorSetFromJson(const json& j, const fs::path& src) {
  if (!j.is_object() || !j.contains("format") || j["format"] != kFormat)
    throw FormatError(src, fmt::format("not a prior file: 'format' must be \"{}\"", kFormat));
  if (!j.contains("version") || j["version"] != 1)
    throw FormatError(src, fmt::format("unsupported prior file version {}",
                                       j.contains("version") ? j["version"].dump() : "(none)"));
  const json& nl = Field(j, "num_labels", src, "prior file");
  if (!nl.is_number_integer() || nl.get<int>() < 2 || nl.get<int>() > 256)
    throw FormatError(src, fmt::format("num_labels {} must be an integer in [2, 256]", nl.dump()));
  const int n = nl.get<int>();
  const bool has_default = j.contains("default");
  PriorSet priors(n, has_default ? PriorFromJson(j["default"], src, "default")
                                 : WulffPrior{{WulffShape::Ball(0)}});
  std::set<std::pair<int, int>> seen;
  const json& list = Field(j, "transitions", src, "prior file");
  if (!list.is_array()) throw FormatError(src, "'transitions' must be an array");
  for (size_t t = 0; t < list.size(); ++t) {
    const std::string where = fmt::format("transition {}", t);
    const json& from = Field(list[t], "from", src, where);
    const json& to = Field(list[t], "to", src, where);
    if (!from.is_number_integer() || !to.is_number_integer())
      throw FormatError(src, fmt::format("{}: 'from'/'to' must be integers", where));
    const int a = from.get<int>(), b = to.get<int>();
    if (a < 0 || b < 0 || a >= n || b >= n || a == b)
      throw FormatError(src, fmt::format("{}: labels ({}, {}) must be distinct and in [0, {})",
                                         where, a, b, n));
    if (!seen.insert({std::min(a, b), std::max(a, b)}).second)
      throw FormatError(src, fmt::format("{}: pair ({}, {}) is given twice (in either order)",
                                         where, a, b));
    priors.Set(a, b, PriorFromJson(list[t], src, where));
  }
  if (!has_default && static_cast<int>(seen.size()) != priors.num_pairs()) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        if (!seen.count({a, b}))
          throw FormatError(src, fmt::format("pair ({}, {}) has no prior and there is no "
                                             "'default'", a, b));
  }
  return priors;
}

PriorSet ReadPriorFile(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  CheckJsonDepth(text, path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(path, fmt::format("invalid JSON: {}", e.what()));
  }
  return PriorSetFromJson(j, path);
}

void WritePriorFile(const fs::path& path, const PriorSet& priors) {
  std::string why;
  if (!priors.Check(&why)) throw ValueError(fmt::format("{}: refusing to write: {}", path.string(), why));
  WriteTextFileAtomically(path, PriorSetToJson(priors).dump(2) + "\n");
}

}  // namespace semrec
