#include "engine/synth/cityjson.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"
#include "engine/synth/polygon_triangulation.h"

namespace semrec {
namespace {

using json = nlohmann::json;

CityJsonSurface SurfaceOf(const json& semantics, const json* values_at, const std::string& src) {
  if (!values_at || values_at->is_null()) return CityJsonSurface::kOther;
  if (!values_at->is_number_integer()) return CityJsonSurface::kOther;
  const auto idx = values_at->get<std::int64_t>();
  const json& surfaces = semantics.at("surfaces");
  if (idx < 0 || idx >= static_cast<std::int64_t>(surfaces.size()))
    throw FormatError(src, fmt::format("semantics value {} outside the {} surfaces", idx,
                                       surfaces.size()));
  const std::string type = surfaces[static_cast<size_t>(idx)].value("type", "");
  if (type == "RoofSurface") return CityJsonSurface::kRoof;
  if (type == "WallSurface") return CityJsonSurface::kWall;
  if (type == "GroundSurface") return CityJsonSurface::kGround;
  return CityJsonSurface::kOther;
}

// Appends the surfaces of `boundaries` at nesting `depth` (0 = a surface:
// list of rings) with the parallel semantic `values`.
void CollectSurfaces(const json& boundaries, const json* values, const json* semantics, int depth,
                     size_t num_vertices, const std::string& src, CityJsonObject* object) {
  if (!boundaries.is_array()) throw FormatError(src, "geometry 'boundaries' is not an array");
  if (depth == 0) {
    CityJsonPolygon poly;
    for (const json& ring : boundaries) {
      std::vector<int> r;
      for (const json& i : ring) {
        if (!i.is_number_integer() || i.get<std::int64_t>() < 0 ||
            i.get<std::int64_t>() >= static_cast<std::int64_t>(num_vertices))
          throw FormatError(src, fmt::format("vertex index {} outside 0..{}", i.dump(),
                                             num_vertices - 1));
        r.push_back(i.get<int>());
      }
      poly.rings.push_back(std::move(r));
    }
    poly.surface = semantics ? SurfaceOf(*semantics, values, src) : CityJsonSurface::kOther;
    if (!poly.rings.empty() && poly.rings[0].size() >= 3) object->polygons.push_back(std::move(poly));
    return;
  }
  for (size_t i = 0; i < boundaries.size(); ++i) {
    const json* v = (values && values->is_array() && i < values->size()) ? &(*values)[i] : nullptr;
    CollectSurfaces(boundaries[i], v, semantics, depth - 1, num_vertices, src, object);
  }
}

double LodValue(const json& g) {
  if (!g.contains("lod")) return 0;
  const json& l = g["lod"];
  if (l.is_number()) return l.get<double>();
  if (l.is_string()) {
    try { return std::stod(l.get<std::string>()); } catch (...) { return 0; }
  }
  return 0;
}

}  // namespace

bool CityJsonSceneOptions::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (trees < 0 || trees > 10000 || clutter < 0 || clutter > 10000)
    return fail(fmt::format("trees = {}, clutter = {} must be in 0..10000", trees, clutter));
  if (!(margin_m >= 0 && margin_m <= 1000)) return fail(fmt::format("margin_m = {} must be in [0, 1000]", margin_m));
  if (!(relief_m >= 0 && relief_m <= 5)) return fail(fmt::format("relief_m = {} must be in [0, 5]", relief_m));
  if (!(max_extent_m > 0 && max_extent_m <= 5000))
    return fail(fmt::format("max_extent_m = {} must be in (0, 5000]", max_extent_m));
  return true;
}

CityJsonModel ReadCityJson(const std::filesystem::path& path) {
  const std::string src = path.string();
  json j;
  try {
    const std::string text = ReadFileToString(path);
    CheckJsonDepth(text, path);
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FormatError(path, fmt::format("not valid JSON: {}", e.what()));
  }
  try {
    if (!j.is_object() || j.value("type", "") != "CityJSON")
      throw FormatError(path, "not a CityJSON file ('type' is not \"CityJSON\")");
    CityJsonModel m;
    m.version = j.value("version", "");
    if (m.version != "1.0" && m.version != "1.1" && m.version != "2.0")
      throw FormatError(path, fmt::format("unsupported CityJSON version '{}' (want 1.1 or 2.0)", m.version));
    if (j.contains("metadata") && j["metadata"].is_object())
      m.reference_system = j["metadata"].value("referenceSystem", "");
    Eigen::Vector3d scale = Eigen::Vector3d::Ones(), translate = Eigen::Vector3d::Zero();
    if (j.contains("transform")) {
      for (int k = 0; k < 3; ++k) {
        scale[k] = j["transform"].at("scale").at(k).get<double>();
        translate[k] = j["transform"].at("translate").at(k).get<double>();
      }
      if (!scale.allFinite() || !translate.allFinite() || scale.minCoeff() <= 0)
        throw FormatError(path, "'transform' scale must be finite and > 0, translate finite");
    }
    for (const json& v : j.at("vertices")) {
      if (!v.is_array() || v.size() != 3) throw FormatError(path, fmt::format("vertex {} is not [x, y, z]", v.dump()));
      Eigen::Vector3d p(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
      p = p.cwiseProduct(scale) + translate;
      if (!p.allFinite()) throw FormatError(path, "non-finite vertex");
      m.vertices.push_back(p);
    }
    for (const auto& [id, obj] : j.at("CityObjects").items()) {
      const std::string type = obj.value("type", "");
      const bool is_building = type == "Building" || type == "BuildingPart";
      if (!obj.contains("geometry") || obj["geometry"].empty()) continue;
      const json* best = nullptr;
      for (const json& g : obj["geometry"]) {
        const std::string gt = g.value("type", "");
        if (gt != "Solid" && gt != "MultiSurface" && gt != "CompositeSurface" && gt != "MultiSolid" &&
            gt != "CompositeSolid")
          continue;
        if (!best || LodValue(g) > LodValue(*best)) best = &g;
      }
      if (!best) continue;
      const std::string gt = best->value("type", "");
      const int depth = (gt == "Solid") ? 1 : (gt == "MultiSolid" || gt == "CompositeSolid") ? 2 : 0;
      CityJsonObject o;
      o.id = id;
      o.type = type;
      const json* sem = best->contains("semantics") ? &(*best)["semantics"] : nullptr;
      const json* values = sem && sem->contains("values") ? &(*sem)["values"] : nullptr;
      CollectSurfaces(best->at("boundaries"), values, sem, depth + 1, m.vertices.size(),
                      src + " object '" + id + "'", &o);
      // depth + 1 levels of lists above a surface: the geometry's own list of surfaces.
      if (!o.polygons.empty()) (is_building ? m.buildings : m.other_objects).push_back(std::move(o));
    }
    return m;
  } catch (const json::exception& e) {
    throw FormatError(path, fmt::format("malformed CityJSON: {}", e.what()));
  }
}

double TriangulateObject(const CityJsonModel& model, const CityJsonObject& object,
                         const Eigen::Vector3d& offset, std::vector<Eigen::Vector3d>* triangles,
                         std::vector<CityJsonSurface>* surfaces) {
  double six_v = 0;
  for (const CityJsonPolygon& poly : object.polygons) {
    std::vector<std::vector<Eigen::Vector3d>> rings;
    for (const auto& r : poly.rings) {
      std::vector<Eigen::Vector3d> pts;
      for (int i : r) pts.push_back(model.vertices[static_cast<size_t>(i)] - offset);
      rings.push_back(std::move(pts));
    }
    for (const auto& tri : TriangulatePolygon3D(rings)) {
      for (const auto& p : tri) triangles->push_back(p);
      surfaces->push_back(poly.surface);
      six_v += tri[0].dot(tri[1].cross(tri[2]));
    }
  }
  return six_v / 6.0;
}

}  // namespace semrec
