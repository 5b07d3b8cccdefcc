#include "engine/core/label_set.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/errors.h"
#include "engine/core/json_depth.h"

namespace semrec {

LabelSet::LabelSet() { labels_.push_back({"free", {0, 0, 0}}); }

LabelSet LabelSet::DefaultUrban() {
  LabelSet set;
  // Colours follow the CamVid/Cityscapes conventions where a class exists there.
  set.Add("ground", {128, 64, 128});
  set.Add("building", {128, 0, 0});
  set.Add("vegetation", {128, 128, 0});
  set.Add("clutter", {64, 64, 128});
  return set;
}

int LabelSet::Add(std::string name, Rgb color) {
  if (name.empty()) throw ValueError("label name is empty");
  if (Find(name) >= 0) throw ValueError(fmt::format("label '{}' is defined twice", name));
  labels_.push_back({std::move(name), color});
  return size() - 1;
}

const Label& LabelSet::operator[](int i) const {
  SEMREC_CHECK(i >= 0 && i < size(), "label {} out of range [0, {})", i, size());
  return labels_[static_cast<size_t>(i)];
}

int LabelSet::Find(std::string_view name) const {
  for (int i = 0; i < size(); ++i)
    if (labels_[static_cast<size_t>(i)].name == name) return i;
  return -1;
}

void LabelSet::MapExternal(ExternalClass external) {
  for (const auto& e : external_) {
    if (!external.name.empty() && e.name == external.name)
      throw ValueError(fmt::format("external class '{}' is mapped twice", e.name));
    if (external.id >= 0 && e.id == external.id)
      throw ValueError(fmt::format("external class id {} is mapped twice", e.id));
  }
  if (external.name.empty() && external.id < 0)
    throw ValueError("external class has neither a name nor an id");
  if (external.target == ExternalTarget::kLabel && (external.label < 0 || external.label >= size()))
    throw ValueError(fmt::format("external class '{}' maps to label {}, outside [0, {}]",
                                 external.name, external.label, size() - 1));
  if (external.target != ExternalTarget::kLabel) external.label = -1;
  external_.push_back(std::move(external));
}

std::optional<ExternalClass> LabelSet::ResolveExternal(std::string_view name) const {
  for (const auto& e : external_)
    if (e.name == name) return e;
  return std::nullopt;
}

std::optional<ExternalClass> LabelSet::ResolveExternal(int id) const {
  for (const auto& e : external_)
    if (e.id >= 0 && e.id == id) return e;
  return std::nullopt;
}

bool LabelSet::operator==(const LabelSet& other) const {
  if (labels_.size() != other.labels_.size() || external_.size() != other.external_.size())
    return false;
  for (size_t i = 0; i < labels_.size(); ++i)
    if (labels_[i].name != other.labels_[i].name || labels_[i].color != other.labels_[i].color)
      return false;
  for (size_t i = 0; i < external_.size(); ++i) {
    const auto& a = external_[i];
    const auto& b = other.external_[i];
    if (a.name != b.name || a.id != b.id || a.target != b.target || a.label != b.label)
      return false;
  }
  return true;
}

nlohmann::json LabelSet::ToJson() const {
  nlohmann::json j;
  j["labels"] = nlohmann::json::array();
  for (const auto& l : labels_)
    j["labels"].push_back({{"name", l.name}, {"color", {l.color[0], l.color[1], l.color[2]}}});
  j["external"] = nlohmann::json::array();
  for (const auto& e : external_) {
    nlohmann::json x;
    if (!e.name.empty()) x["name"] = e.name;
    if (e.id >= 0) x["id"] = e.id;
    switch (e.target) {
      case ExternalTarget::kSky: x["to"] = "sky"; break;
      case ExternalTarget::kIgnore: x["to"] = "ignore"; break;
      case ExternalTarget::kLabel: x["to"] = labels_[static_cast<size_t>(e.label)].name; break;
    }
    j["external"].push_back(std::move(x));
  }
  return j;
}

LabelSet LabelSet::FromJson(const nlohmann::json& j, const std::string& source) {
  auto fail = [&](const std::string& what) -> FormatError { return FormatError(source, what); };
  if (!j.is_object() || !j.contains("labels") || !j["labels"].is_array())
    throw fail("expected an object with a 'labels' array");
  const auto& labels = j["labels"];
  if (labels.empty() || !labels[0].is_object() || labels[0].value("name", "") != "free")
    throw fail("labels[0] must be {\"name\": \"free\"} (label 0 is free space)");
  LabelSet set;
  try {
    for (size_t i = 0; i < labels.size(); ++i) {
      const auto& l = labels[i];
      if (!l.is_object() || !l.contains("name") || !l["name"].is_string())
        throw fail(fmt::format("labels[{}].name is missing or not a string", i));
      Rgb color{0, 0, 0};
      if (l.contains("color")) {
        const auto& c = l["color"];
        if (!c.is_array() || c.size() != 3)
          throw fail(fmt::format("labels[{}].color must be [r, g, b]", i));
        for (size_t k = 0; k < 3; ++k) {
          if (!c[k].is_number_integer() || c[k].get<int>() < 0 || c[k].get<int>() > 255)
            throw fail(fmt::format("labels[{}].color[{}] = {} is not an integer in 0..255", i, k,
                                   c[k].dump()));
          color[k] = static_cast<std::uint8_t>(c[k].get<int>());
        }
      }
      if (i == 0) {
        set.labels_[0].color = color;
      } else {
        set.Add(l["name"].get<std::string>(), color);
      }
    }
    if (j.contains("external")) {
      const auto& ext = j["external"];
      if (!ext.is_array()) throw fail("'external' must be an array");
      for (size_t i = 0; i < ext.size(); ++i) {
        const auto& e = ext[i];
        if (!e.is_object() || !e.contains("to") || !e["to"].is_string())
          throw fail(fmt::format("external[{}].to is missing or not a string", i));
        ExternalClass c;
        if (e.contains("name")) {
          if (!e["name"].is_string()) throw fail(fmt::format("external[{}].name is not a string", i));
          c.name = e["name"].get<std::string>();
        }
        if (e.contains("id")) {
          if (!e["id"].is_number_integer() || e["id"].get<int>() < 0)
            throw fail(fmt::format("external[{}].id = {} is not a non-negative integer", i,
                                   e["id"].dump()));
          c.id = e["id"].get<int>();
        }
        const std::string to = e["to"].get<std::string>();
        if (to == "sky") {
          c.target = ExternalTarget::kSky;
        } else if (to == "ignore") {
          c.target = ExternalTarget::kIgnore;
        } else {
          c.target = ExternalTarget::kLabel;
          c.label = set.Find(to);
          if (c.label < 0)
            throw fail(fmt::format("external[{}].to = '{}' is neither a label, 'sky' nor 'ignore'",
                                   i, to));
        }
        set.MapExternal(std::move(c));
      }
    }
  } catch (const ValueError& e) {
    throw fail(e.what());
  }
  return set;
}

LabelSet LabelSet::Load(const std::filesystem::path& path) {
  const std::string text = ReadFileToString(path);
  CheckJsonDepth(text, path);
  nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw FormatError(path, "not valid JSON");
  return FromJson(j, path.string());
}

void LabelSet::Save(const std::filesystem::path& path) const {
  WriteTextFileAtomically(path, ToJson().dump(2) + "\n");
}

}  // namespace semrec
