#include "core/model/overrides.h"

#include <cctype>
#include <cstdlib>

#include "core/io/config_io.h"
#include "core/model/scenario.h"

namespace reinit {

namespace {

struct Step {
  std::string key;  // "" for an index
  size_t index = 0;
};

// "a.b[2].c" as its keys and indices; ConfigError at `where` when malformed
std::vector<Step> parse_path(const std::string& path, const std::string& where) {
  std::vector<Step> steps;
  size_t i = 0;
  const auto bad = [&](const std::string& why) { throw ConfigError(where, "path '" + path + "': " + why); };
  if (path.empty()) bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("an index needs digits in [ ]");
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos)
        bad("index '" + digits + "' is not a whole number up to 99999");
      steps.push_back({"", static_cast<size_t>(std::stoul(digits))});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) bad("ends in '.'");
      }
      continue;
    }
    size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    if (end == i) bad("an empty key");
    steps.push_back({path.substr(i, end - i), 0});
    i = end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("ends in '.'");
    }
  }
  return steps;
}

bool is_scenario_field(const std::string& key) {
  static const Json fields = to_json(Scenario{});
  return fields.contains(key);
}

}  // namespace

void apply_override(Json& doc, const std::string& path, const Json& value, const std::string& where) {
  const std::vector<Step> steps = parse_path(path, where);
  if (!doc.is_object()) throw ConfigError(where, "the config is not an object");
  Json* at = &doc;
  // a scenario field of a sweep-shaped document lives in its base
  if (!steps[0].key.empty() && !doc.contains(steps[0].key) && doc.contains("base") && doc["base"].is_object() &&
      is_scenario_field(steps[0].key))
    at = &doc["base"];
  std::string walked;
  for (size_t s = 0; s < steps.size(); ++s) {
    const Step& st = steps[s];
    if (!st.key.empty()) {
      if (at->is_null()) *at = Json::object();
      if (!at->is_object())
        throw ConfigError(where, "path '" + path + "': " + (walked.empty() ? "the config" : walked) + " is " +
                                     json_type_name(*at) + ", not an object with key '" + st.key + "'");
      at = &(*at)[st.key];
      walked += (walked.empty() ? "" : ".") + st.key;
    } else {
      if (at->is_null()) *at = Json::array();
      if (!at->is_array())
        throw ConfigError(where, "path '" + path + "': " + (walked.empty() ? "the config" : walked) + " is " +
                                     json_type_name(*at) + ", not a list");
      if (st.index > at->size())
        throw ConfigError(where, "path '" + path + "': " + walked + " has " + std::to_string(at->size()) +
                                     " entries; index " + std::to_string(st.index) + " is past its end");
      if (st.index == at->size()) at->push_back(nullptr);
      at = &(*at)[st.index];
      walked += "[" + std::to_string(st.index) + "]";
    }
  }
  *at = value;
}

void apply_set_argument(Json& doc, const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set", "expected PATH=VALUE (e.g. pushes[0].force=120), got '" + arg + "'");
  const std::string path = arg.substr(0, eq), text = arg.substr(eq + 1);
  Json value;
  try {
    value = parse_json_strict(text, "--set " + path);
  } catch (const ConfigError&) {
    value = text;  // a bare word: a string (an enum name, a file name)
  }
  apply_override(doc, path, value, "--set " + path);
}

void apply_set_arguments(Json& doc, const std::vector<std::string>& args) {
  for (const std::string& a : args) apply_set_argument(doc, a);
}

}  // namespace reinit
