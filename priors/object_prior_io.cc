#include "priors/object_prior_io.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/volume/labeled_volume_vdb.h"
#include "engine/volume/vdb_file_check.h"

namespace semrec {
namespace {

constexpr const char* kKindKey = "semrec_kind";
constexpr const char* kKind = "object_prior";
constexpr const char* kVersionKey = "semrec_format_version";
constexpr const char* kGridSpecKey = "semrec_grid_spec";
constexpr const char* kDirectionsKey = "semrec_directions";
constexpr const char* kLabelsKey = "semrec_label_names";
constexpr const char* kTransitionKey = "semrec_transition";
constexpr const char* kDefaultKey = "semrec_default_distance";
constexpr const char* kFloorKey = "semrec_probability_floor";
constexpr const char* kAlignmentKey = "semrec_alignment";
constexpr const char* kTrainingKey = "semrec_training";
constexpr const char* kDirectionIndexKey = "semrec_direction_index";

std::string GridName(int n) { return fmt::format("d_{:03d}", n); }

const openvdb::MetaMap& Meta(const openvdb::MetaMap::Ptr& m, const std::filesystem::path& path) {
  if (!m) throw FormatError(path, "no file metadata");
  return *m;
}

template <typename MetaT>
auto Require(const openvdb::MetaMap& meta, const char* key, const char* type,
             const std::filesystem::path& path) {
  auto value = meta.getMetadata<MetaT>(key);
  if (!value) throw FormatError(path, fmt::format("missing {} metadata '{}'", type, key));
  return value->value();
}

nlohmann::json RequireJson(const openvdb::MetaMap& meta, const char* key,
                           const std::filesystem::path& path) {
  const std::string text = Require<openvdb::StringMetadata>(meta, key, "string", path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(path, fmt::format("metadata '{}' is not valid JSON: {}", key, e.what()));
  }
}

void Write(const std::filesystem::path& tmp, const ObjectPrior& prior) {
  const GridSpec& g = prior.grid;
  const auto transform = ToVdbTransform(g);
  const int nd = prior.num_directions();
  openvdb::GridPtrVec grids;
  std::vector<openvdb::FloatGrid::Accessor> acc;
  std::vector<openvdb::FloatGrid::Ptr> typed;
  for (int n = 0; n < nd; ++n) {
    auto grid = openvdb::FloatGrid::create(prior.default_distance);
    grid->setName(GridName(n));
    grid->setTransform(transform->copy());
    grid->setGridClass(openvdb::GRID_UNKNOWN);
    grid->insertMeta(kDirectionIndexKey, openvdb::Int32Metadata(n));
    const Eigen::Vector3d& dir = prior.directions[n];
    grid->insertMeta("semrec_direction", openvdb::Vec3DMetadata(openvdb::Vec3d(dir.x(), dir.y(), dir.z())));
    typed.push_back(grid);
    grids.push_back(grid);
  }
  for (auto& grid : typed) acc.push_back(grid->getAccessor());
  for (std::int64_t v = 0; v < g.num_voxels(); ++v) {
    const std::int32_t s = prior.slot[static_cast<size_t>(v)];
    if (s < 0) continue;
    const Eigen::Vector3i ijk = g.FromLinearIndex(v);
    const openvdb::Coord c(ijk.x(), ijk.y(), ijk.z());
    const float* d = prior.distances.data() + static_cast<size_t>(s) * static_cast<size_t>(nd);
    for (int n = 0; n < nd; ++n) acc[static_cast<size_t>(n)].setValueOn(c, d[n]);
  }
  nlohmann::json dirs = nlohmann::json::array();
  for (const auto& d : prior.directions.directions()) dirs.push_back({d.x(), d.y(), d.z()});
  openvdb::MetaMap meta;
  meta.insertMeta(kKindKey, openvdb::StringMetadata(kKind));
  meta.insertMeta(kVersionKey, openvdb::Int32Metadata(kObjectPriorFormatVersion));
  meta.insertMeta(kGridSpecKey, openvdb::StringMetadata(g.ToJson().dump()));
  meta.insertMeta(kDirectionsKey,
                  openvdb::StringMetadata(nlohmann::json{{"type", "icosahedron"},
                                                         {"level", prior.directions.level()},
                                                         {"count", nd},
                                                         {"directions", dirs}}
                                              .dump()));
  meta.insertMeta(kLabelsKey,
                  openvdb::StringMetadata(nlohmann::json{"free", prior.object_label}.dump()));
  meta.insertMeta(kTransitionKey, openvdb::StringMetadata(
                                      nlohmann::json{{"from", prior.object_label}, {"to", "free"}}.dump()));
  meta.insertMeta(kDefaultKey, openvdb::FloatMetadata(prior.default_distance));
  meta.insertMeta(kFloorKey, openvdb::FloatMetadata(prior.probability_floor));
  meta.insertMeta(kAlignmentKey, openvdb::StringMetadata(prior.alignment_json));
  meta.insertMeta(kTrainingKey, openvdb::StringMetadata(prior.training_json));
  openvdb::io::File file(tmp.string());
  file.setCompression(openvdb::io::COMPRESS_BLOSC | openvdb::io::COMPRESS_ACTIVE_MASK);
  file.write(grids, meta);
  file.close();
}

ObjectPrior Read(const std::filesystem::path& path) {
  CheckVdbFileStructure(path);
  openvdb::io::File file(path.string());
  file.open(/*delayLoad=*/false);
  const openvdb::MetaMap::Ptr meta_ptr = file.getMetadata();  // a copy: keep it alive
  const openvdb::MetaMap& meta = Meta(meta_ptr, path);
  const std::string kind = Require<openvdb::StringMetadata>(meta, kKindKey, "string", path);
  if (kind != kKind)
    throw FormatError(path, fmt::format("semrec_kind '{}' is not '{}'", kind, kKind));
  const int version = Require<openvdb::Int32Metadata>(meta, kVersionKey, "int32", path);
  if (version < 1 || version > kObjectPriorFormatVersion)
    throw FormatError(path, fmt::format("semrec_format_version {} is not supported (1..{})", version,
                                        kObjectPriorFormatVersion));
  ObjectPrior prior;
  prior.grid = GridSpec::FromJson(RequireJson(meta, kGridSpecKey, path), path.string());
  const nlohmann::json dirs = RequireJson(meta, kDirectionsKey, path);
  if (!dirs.is_object() || dirs.value("type", std::string()) != "icosahedron" ||
      !dirs.contains("level") || !dirs["level"].is_number_integer() || !dirs.contains("count") ||
      !dirs["count"].is_number_integer() || !dirs.contains("directions") || !dirs["directions"].is_array())
    throw FormatError(path, "semrec_directions must hold type 'icosahedron', level, count, directions");
  const int level = dirs["level"].get<int>();
  if (level < 0 || level > DirectionSet::kMaxLevel)
    throw FormatError(path, fmt::format("direction level {} is outside 0..{}", level,
                                        DirectionSet::kMaxLevel));
  prior.directions = DirectionSet::Icosahedron(level);
  const int nd = prior.directions.size();
  if (dirs["count"].get<int>() != nd || static_cast<int>(dirs["directions"].size()) != nd)
    throw FormatError(path, fmt::format("direction count {} (list of {}) disagrees with level {} "
                                        "({} directions)", dirs["count"].get<int>(),
                                        dirs["directions"].size(), level, nd));
  for (int n = 0; n < nd; ++n) {
    const auto& d = dirs["directions"][static_cast<size_t>(n)];
    if (!d.is_array() || d.size() != 3 || !d[0].is_number() || !d[1].is_number() || !d[2].is_number() ||
        (Eigen::Vector3d(d[0].get<double>(), d[1].get<double>(), d[2].get<double>()) - prior.directions[n])
                .norm() > 1e-6)
      throw FormatError(path, fmt::format("direction {} disagrees with the icosahedron of level {}", n, level));
  }
  const nlohmann::json labels = RequireJson(meta, kLabelsKey, path);
  if (!labels.is_array() || labels.size() != 2 || !labels[0].is_string() || !labels[1].is_string() ||
      labels[0].get<std::string>() != "free")
    throw FormatError(path, "semrec_label_names must be [\"free\", \"<object label>\"]");
  prior.object_label = labels[1].get<std::string>();
  const nlohmann::json transition = RequireJson(meta, kTransitionKey, path);
  if (!transition.is_object() || transition.value("from", std::string()) != prior.object_label ||
      transition.value("to", std::string()) != "free")
    throw FormatError(path, fmt::format("semrec_transition must be from '{}' to 'free'", prior.object_label));
  prior.default_distance = Require<openvdb::FloatMetadata>(meta, kDefaultKey, "float", path);
  if (!(std::isfinite(prior.default_distance) && prior.default_distance > 0))
    throw FormatError(path, fmt::format("semrec_default_distance {} must be finite and > 0",
                                        prior.default_distance));
  prior.probability_floor = Require<openvdb::FloatMetadata>(meta, kFloorKey, "float", path);
  RequireJson(meta, kAlignmentKey, path);
  RequireJson(meta, kTrainingKey, path);
  prior.alignment_json = Require<openvdb::StringMetadata>(meta, kAlignmentKey, "string", path);
  prior.training_json = Require<openvdb::StringMetadata>(meta, kTrainingKey, "string", path);

  int count = 0;
  for (auto it = file.beginName(); it != file.endName(); ++it) ++count;
  if (count != nd)
    throw FormatError(path, fmt::format("{} grids for {} directions; need one per direction", count, nd));
  const auto expected = ToVdbTransform(prior.grid);
  const openvdb::CoordBBox bbox = ToVdbBBox(prior.grid);
  prior.slot.assign(static_cast<size_t>(prior.grid.num_voxels()), -1);
  std::int64_t trained = -1;
  for (int n = 0; n < nd; ++n) {
    const std::string name = GridName(n);
    if (!file.hasGrid(name)) throw FormatError(path, fmt::format("no grid '{}' for direction {}", name, n));
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(name));
    if (!grid) throw FormatError(path, fmt::format("grid '{}' is not a float grid", name));
    const auto& t = grid->transform();
    if (!t.isLinear() || !t.voxelSize().eq(expected->voxelSize()) ||
        (t.indexToWorld(openvdb::Vec3d(0, 0, 0)) - expected->indexToWorld(openvdb::Vec3d(0, 0, 0))).length() >
            1e-9 * (1 + prior.grid.origin_m.norm()))
      throw FormatError(path, fmt::format("grid '{}' has a transform that disagrees with the grid spec", name));
    if (grid->background() != prior.default_distance)
      throw FormatError(path, fmt::format("grid '{}' background {} is not the default distance {}", name,
                                          grid->background(), prior.default_distance));
    if (n == 0) {  // slots in linear-index order, from the first grid's topology
      std::vector<std::int64_t> active;
      for (auto it = grid->cbeginValueOn(); it; ++it) {
        if (!it.isVoxelValue()) throw FormatError(path, fmt::format("grid '{}' has an active tile", name));
        const openvdb::Coord c = it.getCoord();
        if (!bbox.isInside(c))
          throw FormatError(path, fmt::format("grid '{}' stores a value outside the dims at ({}, {}, {})",
                                              name, c.x(), c.y(), c.z()));
        active.push_back(prior.grid.LinearIndex({c.x(), c.y(), c.z()}));
      }
      std::sort(active.begin(), active.end());
      for (size_t s = 0; s < active.size(); ++s) prior.slot[static_cast<size_t>(active[s])] = static_cast<std::int32_t>(s);
      trained = static_cast<std::int64_t>(active.size());
      prior.distances.assign(static_cast<size_t>(trained * nd), -1.0f);
    }
    if (static_cast<std::int64_t>(grid->activeVoxelCount()) != trained)
      throw FormatError(path, fmt::format("grid '{}' has {} active voxels, grid 'd_000' {}; the "
                                          "direction grids must share their voxels", name,
                                          grid->activeVoxelCount(), trained));
    for (auto it = grid->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const float v = *it;
      const Eigen::Vector3i ijk(c.x(), c.y(), c.z());
      const std::int32_t s = prior.grid.Contains(ijk) ? prior.slot[static_cast<size_t>(prior.grid.LinearIndex(ijk))] : -1;
      if (!it.isVoxelValue() || s < 0)
        throw FormatError(path, fmt::format("grid '{}' has an active voxel ({}, {}, {}) that 'd_000' lacks",
                                            name, c.x(), c.y(), c.z()));
      if (!(std::isfinite(v) && v >= 0 && v <= prior.default_distance * (1 + 1e-6f)))
        throw FormatError(path, fmt::format("grid '{}' at ({}, {}, {}): distance {} must be finite and in "
                                            "[0, {}]", name, c.x(), c.y(), c.z(), v, prior.default_distance));
      prior.distances[static_cast<size_t>(s) * static_cast<size_t>(nd) + static_cast<size_t>(n)] = v;
    }
  }
  file.close();
  std::string why;
  if (!prior.Check(&why)) throw FormatError(path, why);
  return prior;
}

}  // namespace

void SaveObjectPrior(const std::filesystem::path& path, const ObjectPrior& prior) {
  std::string why;
  if (!prior.Check(&why)) throw ValueError(why);
  EnsureOpenVdbInitialized();
  WriteFileAtomically(path, [&](const std::filesystem::path& tmp) {
    try {
      Write(tmp, prior);
      // OpenVDB ignores write errors (a full disk leaves a cut file), so the
      // written structure is checked before the rename publishes it.
      try {
        CheckVdbFileStructure(tmp);
      } catch (const FormatError& e) {
        throw IoError(path, fmt::format("write incomplete (disk full?): {}", e.what()));
      }
      StampContentUuid(tmp);  // same prior, same bytes
    } catch (const openvdb::Exception& e) {
      throw IoError(path, fmt::format("cannot write object prior: {}", e.what()));
    }
  });
}

ObjectPrior LoadObjectPrior(const std::filesystem::path& path) {
  EnsureOpenVdbInitialized();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw IoError(path, "no such object prior file");
  try {
    return Read(path);
  } catch (const Error&) {
    throw;
  } catch (const openvdb::Exception& e) {
    throw FormatError(path, fmt::format("not a readable OpenVDB object prior: {}", e.what()));
  } catch (const std::bad_alloc&) {
    throw FormatError(path, "corrupt OpenVDB object prior (implausible sizes)");
  } catch (const std::exception& e) {
    throw FormatError(path, fmt::format("corrupt OpenVDB object prior: {}", e.what()));
  }
}

}  // namespace semrec
