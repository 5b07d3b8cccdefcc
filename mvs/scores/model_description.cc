#include "mvs/scores/model_description.h"

#include <cmath>
#include <cstdlib>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"

namespace semrec {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* OrderName(ChannelOrder order) { return order == ChannelOrder::kBgr ? "BGR" : "RGB"; }

std::string TargetName(const NetworkClass& c) {
  switch (c.target) {
    case ExternalTarget::kSky: return "sky";
    case ExternalTarget::kIgnore: return "ignore";
    case ExternalTarget::kLabel: break;
  }
  return c.label;
}

// Typed access to the keys of one JSON object, errors naming file and key.
class Reader {
 public:
  explicit Reader(const fs::path& path) : path_(path) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw FormatError(path_, fmt::format("key '{}': {}", key, what));
  }
  const json& Get(const json& obj, const std::string& key, const std::string& where) const {
    const std::string full = where.empty() ? key : where + "." + key;
    if (!obj.is_object()) Fail(where, "is not an object");
    auto it = obj.find(key);
    if (it == obj.end()) Fail(full, "missing");
    return *it;
  }
  std::string String(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = Get(obj, key, where);
    if (!v.is_string()) Fail(Key(key, where), fmt::format("{} is not a string", v.dump()));
    return v.get<std::string>();
  }
  double Number(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = Get(obj, key, where);
    if (!v.is_number()) Fail(Key(key, where), fmt::format("{} is not a number", v.dump()));
    return v.get<double>();
  }
  int Int(const json& obj, const std::string& key, const std::string& where) const {
    const json& v = Get(obj, key, where);
    if (!v.is_number_integer())
      Fail(Key(key, where), fmt::format("{} is not an integer", v.dump()));
    return v.get<int>();
  }
  std::array<double, 3> Triple(const json& obj, const std::string& key,
                               const std::string& where) const {
    const json& v = Get(obj, key, where);
    if (!v.is_array() || v.size() != 3)
      Fail(Key(key, where), fmt::format("{} is not an array of 3 numbers", v.dump()));
    std::array<double, 3> out{};
    for (size_t i = 0; i < 3; ++i) {
      if (!v[i].is_number()) Fail(Key(key, where), fmt::format("{} is not a number", v[i].dump()));
      out[i] = v[i].get<double>();
    }
    return out;
  }
  static std::string Key(const std::string& key, const std::string& where) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  fs::path path_;
};

bool Finite3(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

}  // namespace

ModelDescription::ModelDescription() : labels{"ground", "building", "vegetation", "clutter"} {}

bool ModelDescription::Check(std::string* why) const {
  auto fail = [&](std::string m) {
    if (why) *why = std::move(m);
    return false;
  };
  if (network.empty()) return fail("network: is empty (must name the ONNX file)");
  if (input_width <= 0 || input_height <= 0)
    return fail(fmt::format("input.width x input.height = {} x {}: must be positive", input_width,
                            input_height));
  if (!Finite3(mean)) return fail("input.mean: must be finite");
  if (!Finite3(stddev) || stddev[0] <= 0 || stddev[1] <= 0 || stddev[2] <= 0)
    return fail(fmt::format("input.std = [{}, {}, {}]: must be finite and > 0", stddev[0],
                            stddev[1], stddev[2]));
  if (!std::isfinite(scale) || scale == 0)
    return fail(fmt::format("input.scale = {}: must be finite and non-zero", scale));
  if (labels.empty()) return fail("labels: must list at least one occupied label");
  std::set<std::string> label_names;
  for (const auto& l : labels) {
    if (l.empty() || l == "free" || l == "sky" || l == "ignore")
      return fail(fmt::format("labels: '{}' is not a valid occupied label name", l));
    if (!label_names.insert(l).second) return fail(fmt::format("labels: '{}' is listed twice", l));
  }
  if (classes.empty()) return fail("classes: must list the network's output channels");
  std::set<std::string> class_names;
  bool any_used = false;
  for (size_t i = 0; i < classes.size(); ++i) {
    const NetworkClass& c = classes[i];
    if (c.name.empty()) return fail(fmt::format("classes[{}].name: is empty", i));
    if (!class_names.insert(c.name).second)
      return fail(fmt::format("classes[{}].name = '{}': listed twice", i, c.name));
    if (c.target == ExternalTarget::kLabel && !label_names.contains(c.label))
      return fail(fmt::format("classes[{}].to = '{}': not 'sky', 'ignore' or one of the labels",
                              i, c.label));
    any_used = any_used || c.target != ExternalTarget::kIgnore;
  }
  if (!any_used) return fail("classes: every class is ignored");
  return true;
}

LabelSet ModelDescription::ToLabelSet() const {
  const LabelSet urban = LabelSet::DefaultUrban();
  LabelSet set;
  for (const auto& name : labels) {
    const int u = urban.Find(name);
    set.Add(name, u > 0 ? urban[u].color : Rgb{160, 160, 160});
  }
  for (size_t i = 0; i < classes.size(); ++i) {
    const NetworkClass& c = classes[i];
    set.MapExternal({c.name, static_cast<int>(i), c.target,
                     c.target == ExternalTarget::kLabel ? set.Find(c.label) : -1});
  }
  return set;
}

std::vector<std::string> ModelDescription::ScoreChannels() const {
  std::vector<std::string> out = {"sky"};
  out.insert(out.end(), labels.begin(), labels.end());
  return out;
}

ModelDescription ReadModelDescription(const fs::path& path) {
  const std::string text = ReadFileToString(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers too large
    throw FormatError(path, fmt::format("not valid JSON: {}", e.what()));
  }
  const Reader r(path);
  if (!j.is_object()) r.Fail("", "the file must hold a JSON object");
  const int version = r.Int(j, "semrec_model_version", "");
  if (version != kModelDescriptionVersion)
    r.Fail("semrec_model_version", fmt::format("{} is not supported (expected {})", version,
                                               kModelDescriptionVersion));
  ModelDescription m;
  m.name = j.contains("name") ? r.String(j, "name", "") : "";
  m.network = r.String(j, "network", "");
  const json& in = r.Get(j, "input", "");
  m.input_width = r.Int(in, "width", "input");
  m.input_height = r.Int(in, "height", "input");
  const std::string order = r.String(in, "channel_order", "input");
  if (order == "BGR") {
    m.channel_order = ChannelOrder::kBgr;
  } else if (order == "RGB") {
    m.channel_order = ChannelOrder::kRgb;
  } else {
    r.Fail("input.channel_order", fmt::format("'{}' is neither \"BGR\" nor \"RGB\"", order));
  }
  m.mean = r.Triple(in, "mean", "input");
  m.stddev = r.Triple(in, "std", "input");
  m.scale = r.Number(in, "scale", "input");
  const std::string output = r.String(j, "output", "");
  if (output != "logits" && output != "probabilities")
    r.Fail("output", fmt::format("'{}' is neither \"logits\" nor \"probabilities\"", output));
  m.outputs_logits = output == "logits";
  if (j.contains("labels")) {
    const json& labels = j["labels"];
    if (!labels.is_array()) r.Fail("labels", fmt::format("{} is not an array", labels.dump()));
    m.labels.clear();
    for (const json& l : labels) {
      if (!l.is_string()) r.Fail("labels", fmt::format("{} is not a string", l.dump()));
      m.labels.push_back(l.get<std::string>());
    }
  }
  const json& classes = r.Get(j, "classes", "");
  if (!classes.is_array() || classes.empty())
    r.Fail("classes", "must be a non-empty array of {\"name\", \"to\"} objects");
  for (size_t i = 0; i < classes.size(); ++i) {
    const std::string where = fmt::format("classes[{}]", i);
    NetworkClass c;
    c.name = r.String(classes[i], "name", where);
    const std::string to = r.String(classes[i], "to", where);
    if (to == "sky") {
      c.target = ExternalTarget::kSky;
    } else if (to == "ignore") {
      c.target = ExternalTarget::kIgnore;
    } else {
      c.target = ExternalTarget::kLabel;
      c.label = to;
      bool known = false;
      for (const auto& l : m.labels) known = known || l == to;
      if (!known)
        r.Fail(where + ".to", fmt::format("'{}' (class '{}') is not 'sky', 'ignore' or one of "
                                          "the labels [{}]",
                                          to, c.name, fmt::join(m.labels, ", ")));
    }
    m.classes.push_back(std::move(c));
  }
  std::string why;
  if (!m.Check(&why)) throw FormatError(path, why);
  return m;
}

void WriteModelDescription(const fs::path& path, const ModelDescription& m) {
  std::string why;
  if (!m.Check(&why)) throw ValueError(fmt::format("{}: {}", path.string(), why));
  json classes = json::array();
  for (const auto& c : m.classes) classes.push_back({{"name", c.name}, {"to", TargetName(c)}});
  json j = {{"semrec_model_version", kModelDescriptionVersion},
            {"name", m.name},
            {"network", m.network},
            {"input",
             {{"width", m.input_width},
              {"height", m.input_height},
              {"channel_order", OrderName(m.channel_order)},
              {"mean", m.mean},
              {"std", m.stddev},
              {"scale", m.scale}}},
            {"output", m.outputs_logits ? "logits" : "probabilities"},
            {"labels", m.labels},
            {"classes", classes}};
  WriteTextFileAtomically(path, j.dump(2) + "\n");
}

fs::path FindNetworkFile(const ModelDescription& model, const fs::path& description_path,
                         const fs::path& model_dir) {
  const fs::path file = model.network;
  if (file.is_absolute()) {
    if (fs::is_regular_file(file)) return file;
    throw IoError(file, "network file does not exist");
  }
  std::vector<fs::path> dirs;
  if (!model_dir.empty()) {
    dirs.push_back(model_dir);
  } else {
    if (const char* env = std::getenv("SEMREC_MODELS"); env && *env) dirs.emplace_back(env);
    if (!description_path.empty()) dirs.push_back(description_path.parent_path());
    if (const char* env = std::getenv("SEMREC_SHARED_DATA"); env && *env)
      dirs.push_back(fs::path(env) / "models");
  }
  std::vector<std::string> tried;
  for (const fs::path& dir : dirs) {
    const fs::path candidate = (dir.empty() ? fs::path(".") : dir) / file;
    if (fs::is_regular_file(candidate)) return candidate;
    tried.push_back(candidate.string());
  }
  throw IoError(file, fmt::format("network file not found (tried: {}; set --model-dir or "
                                  "SEMREC_MODELS)",
                                  tried.empty() ? "nothing" : fmt::format("{}", fmt::join(tried, ", "))));
}

}  // namespace semrec
