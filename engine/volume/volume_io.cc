#include "engine/volume/volume_io.h"

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"
#include "engine/volume/labeled_volume_vdb.h"
#include "engine/volume/vdb_file_check.h"

namespace semrec {
namespace {

constexpr const char* kVersionKey = "semrec_format_version";
constexpr const char* kLabelSetKey = "semrec_label_set";
constexpr const char* kGridSpecKey = "semrec_grid_spec";
constexpr const char* kUpAxisKey = "semrec_up_axis";
constexpr const char* kProducerKey = "semrec_producer";
constexpr const char* kParametersKey = "semrec_parameters";
constexpr const char* kLabelIndexKey = "semrec_label";

std::string RequireString(const openvdb::MetaMap& meta, const char* key,
                          const std::filesystem::path& path) {
  auto value = meta.getMetadata<openvdb::StringMetadata>(key);
  if (!value) throw FormatError(path, fmt::format("missing string metadata '{}'", key));
  return value->value();
}

int RequireInt(const openvdb::MetaMap& meta, const char* key, const std::filesystem::path& path) {
  auto value = meta.getMetadata<openvdb::Int32Metadata>(key);
  if (!value) throw FormatError(path, fmt::format("missing int32 metadata '{}'", key));
  return value->value();
}

nlohmann::json ParseJson(const std::string& text, const char* key,
                         const std::filesystem::path& path) {
  CheckJsonDepth(text, path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, fmt::format("metadata '{}' is not valid JSON: {}", key, e.what()));
  }
}

bool SameTransform(const openvdb::math::Transform& a, const openvdb::math::Transform& b) {
  if (!a.isLinear() || !b.isLinear()) return false;
  for (const auto& index : {openvdb::Vec3d(0, 0, 0), openvdb::Vec3d(1, 1, 1)}) {
    const auto pa = a.indexToWorld(index), pb = b.indexToWorld(index);
    const double tolerance = 1e-9 * (1.0 + pa.length());
    if ((pa - pb).length() > tolerance) return false;
  }
  return a.voxelSize().eq(b.voxelSize());
}

void WriteVolumeFile(const std::filesystem::path& tmp, const LabeledVolume& volume) {
  const auto& impl = volume.impl();
  openvdb::GridPtrVec grids;
  auto labels = impl.label_grid->copy();  // shallow: shares the tree
  labels->setName("labels");
  labels->setGridClass(openvdb::GRID_UNKNOWN);
  grids.push_back(labels);
  for (int i = 0; i < volume.num_labels(); ++i) {
    auto grid = impl.occupancy[static_cast<size_t>(i)]->copy();
    grid->setName("x_" + volume.labels()[i].name);
    grid->setGridClass(i == 0 ? openvdb::GRID_UNKNOWN : openvdb::GRID_FOG_VOLUME);
    grid->insertMeta(kLabelIndexKey, openvdb::Int32Metadata(i));
    grids.push_back(grid);
  }
  openvdb::MetaMap meta;
  meta.insertMeta(kVersionKey, openvdb::Int32Metadata(kVolumeFormatVersion));
  meta.insertMeta(kLabelSetKey, openvdb::StringMetadata(volume.labels().ToJson().dump()));
  meta.insertMeta(kGridSpecKey, openvdb::StringMetadata(volume.spec().ToJson().dump()));
  meta.insertMeta(kUpAxisKey, openvdb::Int32Metadata(volume.spec().up_axis));
  meta.insertMeta(kProducerKey, openvdb::StringMetadata(volume.metadata().producer));
  meta.insertMeta(kParametersKey, openvdb::StringMetadata(volume.metadata().parameters_json));
  openvdb::io::File file(tmp.string());
  file.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
  file.write(grids, meta);
  file.close();
}


// Checks the values of a loaded grid: every stored value inside `bbox` must
// pass `ok`; stored values outside it are a format error too.
template <typename GridT, typename Ok>
void CheckValues(const GridT& grid, const openvdb::CoordBBox& bbox, const std::string& what,
                 Ok&& ok, const std::filesystem::path& path) {
  for (auto it = grid.cbeginValueOn(); it; ++it) {
    const openvdb::CoordBBox box = it.getBoundingBox();
    if (!bbox.isInside(box))
      throw FormatError(path, fmt::format("grid '{}' stores values outside the grid dims at "
                                          "({}, {}, {})", grid.getName(), box.min().x(),
                                          box.min().y(), box.min().z()));
    if (!ok(*it))
      throw FormatError(path, fmt::format("grid '{}' at ({}, {}, {}): {} {}", grid.getName(),
                                          box.min().x(), box.min().y(), box.min().z(), what,
                                          static_cast<double>(*it)));
  }
}

LabeledVolume ReadVolumeFile(const std::filesystem::path& path) {
  CheckVdbFileStructure(path);
  openvdb::io::File file(path.string());
  file.open(/*delayLoad=*/false);
  const openvdb::MetaMap::Ptr meta = file.getMetadata();
  const int version = RequireInt(*meta, kVersionKey, path);
  if (version < 1 || version > kVolumeFormatVersion)
    throw FormatError(path, fmt::format("semrec_format_version {} is not supported (1..{})",
                                        version, kVolumeFormatVersion));
  const std::string source = path.string();
  LabelSet label_set =
      LabelSet::FromJson(ParseJson(RequireString(*meta, kLabelSetKey, path), kLabelSetKey, path),
                         source);
  GridSpec spec = GridSpec::FromJson(
      ParseJson(RequireString(*meta, kGridSpecKey, path), kGridSpecKey, path), source);
  const int up_axis = RequireInt(*meta, kUpAxisKey, path);
  if (up_axis != spec.up_axis)
    throw FormatError(path, fmt::format("semrec_up_axis {} disagrees with the grid spec's {}",
                                        up_axis, spec.up_axis));
  VolumeMetadata metadata;
  metadata.producer = RequireString(*meta, kProducerKey, path);
  metadata.parameters_json = RequireString(*meta, kParametersKey, path);
  if (!nlohmann::json::accept(metadata.parameters_json))
    throw FormatError(path, "metadata 'semrec_parameters' is not valid JSON");

  LabeledVolume volume(std::move(label_set), spec);
  volume.SetMetadata(metadata);
  auto& impl = volume.impl();
  const auto expected = ToVdbTransform(spec);
  const openvdb::CoordBBox bbox = ToVdbBBox(spec);

  std::set<std::string> expected_names{"labels"};
  for (int i = 0; i < volume.num_labels(); ++i) expected_names.insert("x_" + volume.labels()[i].name);
  for (auto it = file.beginName(); it != file.endName(); ++it)
    if (!expected_names.count(it.gridName()))
      throw FormatError(path, fmt::format("grid '{}' matches no label of the label set",
                                          it.gridName()));

  if (!file.hasGrid("labels")) throw FormatError(path, "no grid named 'labels'");
  auto labels = openvdb::gridPtrCast<openvdb::Int32Grid>(file.readGrid("labels"));
  if (!labels) throw FormatError(path, "grid 'labels' is not an int32 grid");
  if (!SameTransform(labels->transform(), *expected))
    throw FormatError(path, "grid 'labels' has a transform that disagrees with the grid spec");
  if (labels->background() != 0)
    throw FormatError(path, fmt::format("grid 'labels' has background {}, expected 0",
                                        labels->background()));
  const int num_labels = volume.num_labels();
  CheckValues(*labels, bbox, "label out of range:",
              [&](int v) { return v >= 0 && v < num_labels; }, path);
  labels->setTransform(expected);
  impl.label_grid = labels;

  for (int i = 0; i < num_labels; ++i) {
    const std::string name = "x_" + volume.labels()[i].name;
    if (!file.hasGrid(name))
      throw FormatError(path, fmt::format("no occupancy grid '{}' for label {}", name, i));
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(name));
    if (!grid) throw FormatError(path, fmt::format("grid '{}' is not a float grid", name));
    if (!SameTransform(grid->transform(), *expected))
      throw FormatError(path, fmt::format("grid '{}' has a transform that disagrees with the "
                                          "grid spec", name));
    if (grid->background() != LabeledVolume::OccupancyBackground(i))
      throw FormatError(path, fmt::format("grid '{}' has background {}, expected {}", name,
                                          grid->background(),
                                          LabeledVolume::OccupancyBackground(i)));
    CheckValues(*grid, bbox, "occupancy not in [0, 1]:",
                [](float v) { return v >= 0.0f && v <= 1.0f; }, path);
    grid->setTransform(expected->copy());
    impl.occupancy[static_cast<size_t>(i)] = grid;
  }
  file.close();
  return volume;
}

}  // namespace

void SaveVolume(const std::filesystem::path& path, const LabeledVolume& volume) {
  EnsureOpenVdbInitialized();
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    try {
      WriteVolumeFile(tmp, volume);
      // OpenVDB ignores write errors (a full disk leaves a cut file that it
      // even loads), so the written structure is checked before publishing.
      try {
        CheckVdbFileStructure(tmp);
      } catch (const FormatError& e) {
        throw IoError(path, fmt::format("write incomplete (disk full?): {}", e.what()));
      }
      StampContentUuid(tmp);
    } catch (const openvdb::Exception& e) {
      throw IoError(path, fmt::format("cannot write volume: {}", e.what()));
    }
  });
}

LabeledVolume LoadVolume(const std::filesystem::path& path) {
  EnsureOpenVdbInitialized();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "no such volume file");
  try {
    return ReadVolumeFile(path);
  } catch (const Error&) {
    throw;
  } catch (const openvdb::IoError& e) {
    throw FormatError(path, fmt::format("not a readable OpenVDB volume: {}", e.what()));
  } catch (const openvdb::Exception& e) {
    throw FormatError(path, fmt::format("bad OpenVDB volume: {}", e.what()));
  } catch (const std::bad_alloc&) {
    throw FormatError(path, "corrupt OpenVDB volume (implausible sizes)");
  } catch (const std::exception& e) {
    throw FormatError(path, fmt::format("corrupt OpenVDB volume: {}", e.what()));
  }
}

}  // namespace semrec
