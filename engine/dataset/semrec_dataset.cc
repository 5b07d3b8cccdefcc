#include "engine/dataset/semrec_dataset.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"
#include "engine/dataset/colmap_model.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace semrec {
namespace {

json RoiJson(const Eigen::AlignedBox3d& roi) {
  if (roi.isEmpty()) return nullptr;
  return {{"min", {roi.min().x(), roi.min().y(), roi.min().z()}}, {"max", {roi.max().x(), roi.max().y(), roi.max().z()}}};
}

constexpr MapKind kKinds[] = {MapKind::kDepth, MapKind::kConfidence, MapKind::kScores, MapKind::kLabels};

fs::path& MapPathOf(View& v, MapKind kind) {
  switch (kind) {
    case MapKind::kDepth: return v.depth_path;
    case MapKind::kConfidence: return v.confidence_path;
    case MapKind::kScores: return v.scores_path;
    case MapKind::kLabels: return v.labels_path;
  }
  return v.depth_path;
}

fs::path MapRelPath(const std::string& folder, MapKind kind, const std::string& image_name) {
  fs::path rel(image_name);
  rel.replace_extension(MapExtension(kind));
  return fs::path(folder) / rel;
}

Eigen::Vector3d Vec3(const json& j, const fs::path& file, const std::string& key) {
  if (!j.is_array() || j.size() != 3)
    throw FormatError(file, fmt::format("'{}' must be an array of 3 numbers, got {}", key, j.dump()));
  Eigen::Vector3d v;
  for (size_t k = 0; k < 3; ++k) {
    if (!j[k].is_number() || !std::isfinite(j[k].get<double>()))
      throw FormatError(file, fmt::format("'{}'[{}] = {} is not a finite number", key, k, j[k].dump()));
    v[static_cast<Eigen::Index>(k)] = j[k].get<double>();
  }
  return v;
}

std::string StringField(const json& j, const char* key, const std::string& fallback, const fs::path& file) {
  if (!j.contains(key)) return fallback;
  if (!j[key].is_string() || j[key].get<std::string>().empty())
    throw FormatError(file, fmt::format("'{}' must be a non-empty string, got {}", key, j[key].dump()));
  return j[key].get<std::string>();
}

}  // namespace

std::string_view MapFolderName(MapKind kind) {
  switch (kind) {
    case MapKind::kDepth: return "depth";
    case MapKind::kConfidence: return "confidence";
    case MapKind::kScores: return "scores";
    case MapKind::kLabels: return "labels";
  }
  return "";
}

std::string_view MapExtension(MapKind kind) { return kind == MapKind::kLabels ? ".png" : ".exr"; }

fs::path SemrecMapPath(const fs::path& root, MapKind kind, const std::string& image_name) {
  return root / MapRelPath(std::string(MapFolderName(kind)), kind, image_name);
}

bool IsSemrecDataset(const fs::path& dir) { return fs::is_regular_file(dir / kSemrecDatasetFile); }

Dataset ReadSemrecDataset(const fs::path& dir) {
  const fs::path file = dir / kSemrecDatasetFile;
  const std::string text = ReadFileToString(file);
  CheckJsonDepth(text, file);
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw FormatError(file, "not valid JSON");
  if (!j.is_object()) throw FormatError(file, "expected a JSON object");
  if (!j.contains("semrec_dataset_version") || !j["semrec_dataset_version"].is_number_integer())
    throw FormatError(file, "missing integer 'semrec_dataset_version'");
  const int version = j["semrec_dataset_version"].get<int>();
  if (version != kSemrecDatasetVersion)
    throw FormatError(file, fmt::format("semrec_dataset_version {} is not supported (this build reads {})",
                                        version, kSemrecDatasetVersion));
  const fs::path sparse = dir / StringField(j, "sparse", "sparse", file);
  fs::path images(StringField(j, "images", "images", file));
  if (images.is_relative()) images = dir / images;

  Dataset d = ReadColmapModel(sparse, images);
  d.source = dir;
  d.source_format = "semrec";
  if (j.contains("labels")) d.labels = LabelSet::FromJson(j["labels"], file.string() + " 'labels'");
  if (j.contains("roi") && !j["roi"].is_null()) {
    const json& roi = j["roi"];
    if (!roi.is_object() || !roi.contains("min") || !roi.contains("max"))
      throw FormatError(file, "'roi' must be null or {\"min\": [x,y,z], \"max\": [x,y,z]}");
    const Eigen::Vector3d lo = Vec3(roi["min"], file, "roi.min"), hi = Vec3(roi["max"], file, "roi.max");
    if ((lo.array() > hi.array()).any())
      throw FormatError(file, fmt::format("'roi' min ({}, {}, {}) exceeds max ({}, {}, {})", lo.x(), lo.y(),
                                          lo.z(), hi.x(), hi.y(), hi.z()));
    d.roi = Eigen::AlignedBox3d(lo, hi);
  }
  if (j.contains("up") && !j["up"].is_null()) {
    const Eigen::Vector3d up = Vec3(j["up"], file, "up");
    if (up.norm() < 1e-12) throw FormatError(file, "'up' is the zero vector");
    d.up = up.normalized();
  }
  if (j.contains("scale_m_per_unit")) {
    const json& s = j["scale_m_per_unit"];
    if (!s.is_number() || !(s.get<double>() > 0) || !std::isfinite(s.get<double>()))
      throw FormatError(file, fmt::format("'scale_m_per_unit' = {} must be a positive number", s.dump()));
    d.scale_m_per_unit = s.get<double>();
  }
  if (j.contains("scale_known")) {
    if (!j["scale_known"].is_boolean())
      throw FormatError(file, fmt::format("'scale_known' = {} must be true or false", j["scale_known"].dump()));
    d.scale_known = j["scale_known"].get<bool>();
  } else {
    // Written before the field: the formats with metric cameras, or a scale other than the default.
    const std::string was = j.contains("source_format") && j["source_format"].is_string()
                                ? j["source_format"].get<std::string>()
                                : "";
    d.scale_known = was == "strecha" || was == "middlebury" || d.scale_m_per_unit != 1.0;
  }
  json maps = j.contains("maps") ? j["maps"] : json::object();
  if (!maps.is_object()) throw FormatError(file, "'maps' must be an object of folder names");
  for (MapKind kind : kKinds) {
    const std::string folder = StringField(maps, std::string(MapFolderName(kind)).c_str(),
                                           std::string(MapFolderName(kind)), file);
    for (View& v : d.views) {
      const fs::path p = dir / MapRelPath(folder, kind, v.name);
      if (fs::is_regular_file(p)) MapPathOf(v, kind) = p;
    }
  }
  return d;
}

void WriteSemrecDataset(const Dataset& d, const fs::path& dir) {
  json j;
  j["semrec_dataset_version"] = kSemrecDatasetVersion;
  j["sparse"] = "sparse";
  std::string images = "images";
  if (!d.image_dir.empty()) {
    std::error_code ec;
    const fs::path abs_images = fs::weakly_canonical(fs::absolute(d.image_dir), ec);
    const fs::path abs_dir = fs::weakly_canonical(fs::absolute(dir), ec);
    const fs::path rel = abs_images.lexically_relative(abs_dir);
    const bool inside = !rel.empty() && *rel.begin() != "..";
    images = inside ? rel.generic_string() : abs_images.generic_string();
  }
  j["images"] = images;
  j["maps"] = json::object();
  for (MapKind kind : kKinds) j["maps"][std::string(MapFolderName(kind))] = std::string(MapFolderName(kind));
  j["labels"] = d.labels.ToJson();
  j["roi"] = RoiJson(d.roi);
  j["up"] = d.up ? json{d.up->x(), d.up->y(), d.up->z()} : json(nullptr);
  j["scale_m_per_unit"] = d.scale_m_per_unit;
  j["scale_known"] = d.scale_known;
  j["source"] = d.source.string();
  j["source_format"] = d.source_format;
  WriteColmapModel(d, dir / "sparse", ColmapModelFormat::kText);
  WriteTextFileAtomically(dir / kSemrecDatasetFile, j.dump(2) + "\n");
}

void WriteSemrecDatasetRoi(const fs::path& dir, const Eigen::AlignedBox3d& roi) {
  const fs::path file = dir / kSemrecDatasetFile;
  const std::string text = ReadFileToString(file);
  CheckJsonDepth(text, file);
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) throw FormatError(file, "not a JSON object");
  j["roi"] = RoiJson(roi);
  WriteTextFileAtomically(file, j.dump(2) + "\n");
}

}  // namespace semrec
