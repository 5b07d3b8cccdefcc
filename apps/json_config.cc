#include "apps/json_config.h"

#include <cstdlib>
#include <iterator>

#include <nlohmann/json.hpp>

#include "engine/core/errors.h"
#include "engine/core/json_depth.h"

namespace semrec::app {
namespace {

using nlohmann::json;

// Options that steer the program itself rather than a computation.
bool IsMetaOption(const std::string& name) {
  return name == "help" || name == "help-all" || name == "config" || name == "write-config" ||
         name == "version";
}

// "3" -> 3, "0.5" -> 0.5, "true" -> true, otherwise the string.
json TypedValue(const std::string& text) {
  if (text == "true") return true;
  if (text == "false") return false;
  if (!text.empty()) {
    char* end = nullptr;
    long long i = std::strtoll(text.c_str(), &end, 10);
    if (end && *end == '\0') return i;
    double d = std::strtod(text.c_str(), &end);
    if (end && *end == '\0') return d;
  }
  return text;
}

// CLI11 renders a vector default as "[1,2]".
std::vector<std::string> SplitDefault(const std::string& text) {
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return {text};
  std::vector<std::string> parts;
  std::string inner = text.substr(1, text.size() - 2), part;
  for (char c : inner) {
    if (c == ',') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!inner.empty()) parts.push_back(part);
  return parts;
}

json OptionsToJson(const CLI::App* app, bool default_also) {
  json out = json::object();
  for (const CLI::Option* opt : app->get_options({})) {
    std::string name = opt->get_single_name();
    if (name.empty() || IsMetaOption(name)) continue;
    if (opt->get_expected_max() == 0) {  // a flag: present or not
      if (opt->count() > 0 || default_also) out[name] = opt->count() > 0 && opt->as<bool>();
      continue;
    }
    std::vector<std::string> values;
    if (opt->count() > 0) {
      values = opt->results();
    } else if (default_also && !opt->get_default_str().empty()) {
      values = SplitDefault(opt->get_default_str());
    } else {
      continue;
    }
    if (values.size() == 1 && opt->get_expected_max() <= 1) {
      out[name] = TypedValue(values[0]);
    } else {
      json array = json::array();
      for (const auto& v : values) array.push_back(TypedValue(v));
      out[name] = array;
    }
  }
  for (const CLI::App* sub : app->get_subcommands({})) {
    if (!sub->parsed()) continue;  // only the command that runs
    out[sub->get_name()] = OptionsToJson(sub, default_also);
  }
  return out;
}

std::string Scalar(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  return value.dump();
}

void JsonToItems(const json& object, std::vector<std::string>& parents,
                 std::vector<CLI::ConfigItem>& items) {
  for (const auto& [key, value] : object.items()) {
    if (value.is_object()) {
      parents.push_back(key);
      JsonToItems(value, parents, items);
      parents.pop_back();
      continue;
    }
    CLI::ConfigItem item;
    item.parents = parents;
    item.name = key;
    if (value.is_array()) {
      for (const auto& v : value) item.inputs.push_back(Scalar(v));
    } else {
      item.inputs.push_back(Scalar(value));
    }
    items.push_back(std::move(item));
  }
}

}  // namespace

std::string JsonConfig::to_config(const CLI::App* app, bool default_also, bool /*write_description*/,
                                  std::string /*prefix*/) const {
  return OptionsToJson(app, default_also).dump(2) + "\n";
}

std::vector<CLI::ConfigItem> JsonConfig::from_config(std::istream& input) const {
  std::string text((std::istreambuf_iterator<char>(input)), std::istreambuf_iterator<char>());
  json root;
  try {
    CheckJsonDepth(text, "config");
  } catch (const Error& e) {  // CLI11 reports its own error types
    throw CLI::ConversionError(e.what());
  }
  try {
    root = json::parse(text);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers too large
    throw CLI::ConversionError(std::string("config is not valid JSON: ") + e.what());
  }
  if (!root.is_object()) throw CLI::ConversionError("config JSON must be an object");
  std::vector<std::string> parents;
  std::vector<CLI::ConfigItem> items;
  JsonToItems(root, parents, items);
  return items;
}

}  // namespace semrec::app
