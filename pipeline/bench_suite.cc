#include "pipeline/bench_suite.h"

#include <cstdlib>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Reads the keys of one JSON object strictly: every key must be taken by a
// Get* call before Finish(), values must have the asked type. Errors name the
// file and the key path ("configurations[1].smoothness").
class Fields {
 public:
  Fields(const json& object, const fs::path& file, std::string where)
      : object_(object), file_(file), where_(std::move(where)) {
    if (!object_.is_object()) Fail(where_, "expected an object, got " + Brief(object_));
  }

  [[noreturn]] void Fail(const std::string& key_path, const std::string& what) const {
    throw FormatError(file_, fmt::format("{}: {}", key_path, what));
  }
  std::string Path(const std::string& key) const {
    return where_.empty() ? key : where_ + "." + key;
  }
  const json* Find(const std::string& key) {
    used_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }
  template <typename T>
  void Number(const std::string& key, T* out) {
    const json* v = Find(key);
    if (!v) return;
    if constexpr (std::is_integral_v<T>) {
      if (!v->is_number_integer()) Fail(Path(key), "expected an integer, got " + Brief(*v));
      const auto value = v->get<long long>();
      if (std::is_unsigned_v<T> && value < 0) Fail(Path(key), "must be >= 0, got " + Brief(*v));
      *out = static_cast<T>(value);
    } else {
      if (!v->is_number()) Fail(Path(key), "expected a number, got " + Brief(*v));
      *out = v->get<T>();
    }
  }
  bool String(const std::string& key, std::string* out) {
    const json* v = Find(key);
    if (!v) return false;
    if (!v->is_string()) Fail(Path(key), "expected a string, got " + Brief(*v));
    *out = v->get<std::string>();
    return true;
  }
  std::string RequiredString(const std::string& key) {
    std::string s;
    if (!String(key, &s)) Fail(Path(key), "is required");
    return s;
  }
  bool Bool(const std::string& key, bool* out) {
    const json* v = Find(key);
    if (!v) return false;
    if (!v->is_boolean()) Fail(Path(key), "expected true or false, got " + Brief(*v));
    *out = v->get<bool>();
    return true;
  }
  // A file path: relative to the suite's folder; "$SEMREC_SHARED_DATA/" expanded.
  fs::path Resolve(const std::string& key, const std::string& text) const {
    static const std::string kShared = "$SEMREC_SHARED_DATA";
    if (text.rfind(kShared, 0) == 0) {
      const char* env = std::getenv("SEMREC_SHARED_DATA");
      if (!env || !*env)
        Fail(Path(key), fmt::format("'{}' needs the environment variable SEMREC_SHARED_DATA", text));
      return fs::path(env) / fs::path(text.substr(kShared.size())).relative_path();
    }
    const fs::path p(text);
    return p.is_absolute() ? p : file_.parent_path() / p;
  }
  std::optional<fs::path> PathValue(const std::string& key) {
    std::string s;
    if (!String(key, &s)) return std::nullopt;
    return Resolve(key, s);
  }
  std::vector<fs::path> PathList(const std::string& key) {
    std::vector<fs::path> out;
    const json* v = Find(key);
    if (!v) return out;
    if (!v->is_array()) Fail(Path(key), "expected a list of paths, got " + Brief(*v));
    for (size_t i = 0; i < v->size(); ++i) {
      const std::string k = fmt::format("{}[{}]", key, i);
      if (!(*v)[i].is_string()) Fail(Path(k), "expected a path, got " + Brief((*v)[i]));
      out.push_back(Resolve(k, (*v)[i].get<std::string>()));
    }
    return out;
  }
  const fs::path& file() const { return file_; }
  const std::string& where() const { return where_; }
  void Finish() const {
    for (const auto& [key, value] : object_.items())
      if (!used_.count(key)) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        Fail(Path(key), fmt::format("unknown key (known here: {})", known));
      }
  }
  static std::string Brief(const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
  }

 private:
  const json& object_;
  fs::path file_;
  std::string where_;
  std::set<std::string> used_;
};

void CheckName(Fields& f, const std::string& key, const std::string& name) {
  static const std::regex kName("[A-Za-z0-9_.+-]+");
  if (!std::regex_match(name, kName) || name == "." || name == "..")
    f.Fail(f.Path(key), fmt::format("'{}' must match [A-Za-z0-9_.+-]+ (it names a folder)", name));
}

template <typename Options>
void CheckOptions(Fields& f, const std::string& where, const Options& options) {
  std::string why;
  if (!options.Check(&why)) f.Fail(where, why);
}

void ReadSynthScene(Fields& f, BenchScene* scene) {
  SynthOptions& s = scene->synth;
  f.Number("seed", &s.seed);
  f.Number("gt_voxel_size_m", &s.voxel_size_m);
  if (auto p = f.PathValue("input")) s.input = *p;
  f.String("mesh_label", &s.mesh_label);
  if (const json* v = f.Find("town")) {
    Fields t(*v, f.file(), f.Path("town"));
    t.Number("blocks_x", &s.town.blocks_x);
    t.Number("blocks_y", &s.town.blocks_y);
    t.Number("block_m", &s.town.block_m);
    t.Number("street_m", &s.town.street_m);
    t.Number("relief_m", &s.town.relief_m);
    t.Number("trees_per_side", &s.town.trees_per_side);
    t.Number("clutter_per_side", &s.town.clutter_per_side);
    t.Finish();
  }
  if (const json* v = f.Find("cityjson")) {
    Fields c(*v, f.file(), f.Path("cityjson"));
    c.Number("trees", &s.cityjson.trees);
    c.Number("clutter", &s.cityjson.clutter);
    c.Number("margin_m", &s.cityjson.margin_m);
    c.Number("relief_m", &s.cityjson.relief_m);
    c.Number("max_extent_m", &s.cityjson.max_extent_m);
    c.Finish();
  }
  if (const json* v = f.Find("cameras")) {
    Fields c(*v, f.file(), f.Path("cameras"));
    c.Number("street_views", &s.cameras.street_views);
    c.Number("orbit_views", &s.cameras.orbit_views);
    c.Number("aerial_views", &s.cameras.aerial_views);
    c.Number("width_px", &s.cameras.width_px);
    c.Number("height_px", &s.cameras.height_px);
    c.Number("hfov_deg", &s.cameras.hfov_deg);
    c.Number("street_height_m", &s.cameras.street_height_m);
    c.Number("orbit_height_m", &s.cameras.orbit_height_m);
    c.Number("aerial_height_m", &s.cameras.aerial_height_m);
    c.Finish();
  }
  if (const json* v = f.Find("depth_noise")) {
    Fields d(*v, f.file(), f.Path("depth_noise"));
    d.Number("sigma_per_m2", &s.depth_noise.sigma_per_m2);
    d.Number("outlier_fraction", &s.depth_noise.outlier_fraction);
    d.Number("hole_fraction", &s.depth_noise.hole_fraction);
    d.Number("hole_blob_px", &s.depth_noise.hole_blob_px);
    d.Finish();
  }
  if (const json* v = f.Find("score_noise")) {
    Fields n(*v, f.file(), f.Path("score_noise"));
    n.Number("confusion", &s.score_noise.confusion);
    n.Number("blob_px", &s.score_noise.blob_px);
    n.Number("logit_margin", &s.score_noise.logit_margin);
    n.Number("boundary_blur_px", &s.score_noise.boundary_blur_px);
    n.Number("logit_noise", &s.score_noise.logit_noise);
    n.Number("temperature", &s.score_noise.temperature);
    n.Finish();
  }
  s.out_dir = "scene";  // placeholder so that Check passes; the bench sets it
  CheckOptions(f, f.where(), s);
  s.out_dir.clear();
}

BenchScene ReadScene(const json& j, const fs::path& file, const std::string& where) {
  Fields f(j, file, where);
  BenchScene scene;
  scene.name = f.RequiredString("name");
  CheckName(f, "name", scene.name);
  const std::string source = f.RequiredString("source");
  if (source == "town" || source == "cityjson" || source == "mesh") {
    scene.synthetic = true;
    scene.synth.source = source == "town"       ? SceneSource::kTown
                         : source == "cityjson" ? SceneSource::kCityJson
                                                : SceneSource::kMesh;
    scene.reproj_view_stride = 2;
    ReadSynthScene(f, &scene);
    if (source != "town" && scene.synth.input.empty())
      f.Fail(f.Path("input"), fmt::format("is required for source '{}'", source));
  } else if (source == "dataset") {
    scene.synthetic = false;
    auto dataset = f.PathValue("dataset");
    auto gt = f.PathValue("gt");
    if (!dataset) f.Fail(f.Path("dataset"), "is required for source 'dataset'");
    if (!gt) f.Fail(f.Path("gt"), "is required for source 'dataset'");
    scene.dataset = *dataset;
    scene.gt = *gt;
  } else {
    f.Fail(f.Path("source"),
           fmt::format("'{}' is not one of town, cityjson, mesh, dataset", source));
  }
  f.Number("reproj_view_stride", &scene.reproj_view_stride);
  if (scene.reproj_view_stride < 0)
    f.Fail(f.Path("reproj_view_stride"), "must be >= 0 (0 = no reprojection)");
  scene.spec = j;
  if (!scene.synth.input.empty()) scene.spec["input"] = scene.synth.input.string();
  if (!scene.synthetic) {
    scene.spec["dataset"] = scene.dataset.string();
    scene.spec["gt"] = scene.gt.string();
  }
  f.Finish();
  return scene;
}

// The reconstruction keys of a configuration (and of "defaults").
void ReadReconstructKeys(Fields& f, BenchConfiguration* c) {
  ReconstructOptions& r = c->reconstruct;
  std::string kind;
  if (f.String("dataterm", &kind)) {
    try {
      r.dataterm.kind = ParseDataTermKind(kind);
    } catch (const ValueError& e) {
      f.Fail(f.Path("dataterm"), e.what());
    }
  }
  f.Number("voxel_size_m", &r.grid.voxel_size_m);
  f.Number("max_voxels", &r.grid.max_voxels);
  f.Number("smoothness", &r.smoothness);
  f.Number("max_iterations", &r.solver.max_iterations);
  f.Number("gap_tolerance", &r.solver.gap_tolerance);
  f.Number("coarse_levels", &r.coarse_levels);
  f.Number("coarse_iterations", &r.coarse_iterations);
  f.Number("band_voxels", &r.dataterm.band_voxels);
  f.Number("beta", &r.dataterm.beta);
  f.Number("class_weight", &r.dataterm.class_weight);
  f.Number("class_depth_voxels", &r.dataterm.class_depth_voxels);
  f.Number("class_label_depth_voxels", &r.dataterm.class_label_depth_voxels);
  f.Number("class_offset_voxels", &r.dataterm.class_offset_voxels);
  f.Number("class_offset_sigmas", &r.dataterm.class_offset_sigmas);
  f.Number("free_class_cost_mix", &r.dataterm.free_class_cost_mix);
  f.Bool("class_precision_weighting", &r.dataterm.class_precision_weighting);
  f.Number("band_spread", &r.dataterm.band_spread);
  f.Number("sky_weight", &r.dataterm.sky_weight);
  f.Number("free_space_weight", &r.dataterm.free_space_weight);
  f.Number("near_free_fraction", &r.dataterm.near_free_fraction);
  f.Number("near_free_percentile", &r.dataterm.near_free_percentile);
  f.Number("camera_free_radius_voxels", &r.dataterm.camera_free_radius_voxels);
  f.Number("camera_free_weight", &r.dataterm.camera_free_weight);
  f.Number("tsdf_truncation_voxels", &r.dataterm.tsdf_truncation_voxels);
  f.Number("depth_sigma_per_m2", &r.dataterm.depth_sigma_per_m2);
  f.Number("band_sigmas", &r.dataterm.band_sigmas);
  f.Bool("tsdf_space_carving", &r.dataterm.tsdf_space_carving);
  f.Number("evidence_budget_mib", &r.dataterm.evidence_budget_mib);
  f.Bool("ground_below_grid", &r.ground_below_grid);
  if (const json* v = f.Find("prior")) {
    if (v->is_string()) {
      const std::string p = v->get<std::string>();
      r.prior = (p == "isotropic" || p == "urban") ? p : f.Resolve("prior", p).string();
      c->train_prior.reset();
    } else if (v->is_object()) {
      // {"train": {"cityjson": [...], "meshes": [...], "labels": "..."}}
      Fields p(*v, f.file(), f.Path("prior"));
      const json* train = p.Find("train");
      if (!train) p.Fail(p.Path("train"), "is required when prior is an object");
      Fields t(*train, f.file(), p.Path("train"));
      TrainPriorRunOptions o;
      o.cityjson = t.PathList("cityjson");
      o.meshes = t.PathList("meshes");
      if (auto l = t.PathValue("labels")) o.labels = *l;
      t.Number("scale", &o.train.scale);  // multiplier of the learned costs
      t.Finish();
      p.Finish();
      o.out = "prior.json";  // placeholder for Check; the bench sets it
      CheckOptions(t, p.Path("train"), o);
      c->train_prior = o;
    } else {
      f.Fail(f.Path("prior"), "expected \"isotropic\", \"urban\", a prior file or "
                              "{\"train\": {...}}, got " + Fields::Brief(*v));
    }
  }
}

}  // namespace

BenchSuite ParseBenchSuite(const json& j, const fs::path& source) {
  BenchSuite suite;
  suite.source = source;
  suite.spec = j;
  Fields f(j, source, "");
  f.String("name", &suite.name);
  f.String("description", &suite.description);
  if (suite.name.empty()) suite.name = source.stem().string();
  json defaults = json::object();
  if (const json* d = f.Find("defaults")) {
    Fields probe(*d, source, "defaults");
    BenchConfiguration ignored;
    ReadReconstructKeys(probe, &ignored);
    probe.Finish();
    defaults = *d;
  }
  const json* scenes = f.Find("scenes");
  if (!scenes || !scenes->is_array() || scenes->empty())
    f.Fail("scenes", "expected a non-empty list of scenes");
  std::set<std::string> names;
  for (size_t i = 0; i < scenes->size(); ++i) {
    const std::string where = fmt::format("scenes[{}]", i);
    suite.scenes.push_back(ReadScene((*scenes)[i], source, where));
    if (!names.insert(suite.scenes.back().name).second)
      f.Fail(where + ".name", fmt::format("'{}' is used twice", suite.scenes.back().name));
  }
  const json* configs = f.Find("configurations");
  if (!configs || !configs->is_array() || configs->empty())
    f.Fail("configurations", "expected a non-empty list of configurations");
  names.clear();
  for (size_t i = 0; i < configs->size(); ++i) {
    const std::string where = fmt::format("configurations[{}]", i);
    Fields probe((*configs)[i], source, where);  // an object, else the error names it
    json merged = defaults;
    merged.update((*configs)[i]);
    Fields c(merged, source, where);
    BenchConfiguration config;
    config.name = c.RequiredString("name");
    CheckName(c, "name", config.name);
    ReadReconstructKeys(c, &config);
    c.Finish();
    CheckOptions(c, where, config.reconstruct);
    config.spec = merged;
    if (!config.train_prior && config.reconstruct.prior != "isotropic" &&
        config.reconstruct.prior != "urban")
      config.spec["prior"] = config.reconstruct.prior;
    if (!names.insert(config.name).second)
      f.Fail(where + ".name", fmt::format("'{}' is used twice", config.name));
    suite.configurations.push_back(std::move(config));
  }
  f.Finish();
  return suite;
}

BenchSuite LoadBenchSuite(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  CheckJsonDepth(text, path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers too large
    throw FormatError(path, fmt::format("not valid JSON: {}", e.what()));
  }
  return ParseBenchSuite(j, path);
}

}  // namespace semrec
