#include "fcplan/io/config_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <type_traits>

#include "fcplan/core/edit_distance.hpp"
#include "fcplan/core/error.hpp"

namespace fcplan::io {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Parsing one value from text into a field of each supported type. Returns false if malformed.
bool parse_value(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t == ".nan" || t == "nan" || t == "NaN") { out = std::nan(""); return true; }
  try {
    std::size_t used = 0;
    out = std::stod(t, &used);
    return used == t.size();
  } catch (...) {
    return false;
  }
}
bool parse_value(const std::string& text, int& out) {
  const std::string t = trim(text);
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}
bool parse_value(const std::string& text, std::uint64_t& out) {
  const std::string t = trim(text);
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  return ec == std::errc() && p == t.data() + t.size();
}
bool parse_value(const std::string& text, bool& out) {
  const std::string t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") { out = true; return true; }
  if (t == "false" || t == "0" || t == "no" || t == "off") { out = false; return true; }
  return false;
}
bool parse_value(const std::string& text, std::string& out) {
  out = trim(text);
  if (out.size() >= 2 && (out.front() == '"' || out.front() == '\'') && out.back() == out.front())
    out = out.substr(1, out.size() - 2);
  return true;
}
bool parse_value(const std::string& text, Vec3& out) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '[') t = t.substr(1);
  if (!t.empty() && t.back() == ']') t.pop_back();
  std::replace(t.begin(), t.end(), ',', ' ');
  std::istringstream s(t);
  std::string parts[3], extra;
  if (!(s >> parts[0] >> parts[1] >> parts[2]) || (s >> extra)) return false;
  for (int k = 0; k < 3; ++k)
    if (!parse_value(parts[k], out[k])) return false;
  return true;
}

// The airspace's lists (core/airspace.hpp), written as JSON / YAML flow sequences.
bool parse_json(const std::string& text, nlohmann::json& out) {
  const std::string t = trim(text);
  if (t.empty() || t == "null" || t == "~") {
    out = nlohmann::json::array();
    return true;
  }
  out = nlohmann::json::parse(t, nullptr, false);
  return !out.is_discarded() && out.is_array();
}
template <std::size_t N>
bool parse_numbers(const nlohmann::json& j, std::array<double, N>& out) {
  if (!j.is_array() || j.size() != N) return false;
  for (std::size_t k = 0; k < N; ++k) {
    if (!j[k].is_number()) return false;
    out[k] = j[k].get<double>();
  }
  return true;
}
template <std::size_t N>
bool parse_lists(const nlohmann::json& j, std::vector<std::array<double, N>>& out) {
  out.assign(j.size(), {});
  for (std::size_t i = 0; i < j.size(); ++i)
    if (!parse_numbers(j[i], out[i])) return false;
  return true;
}
template <std::size_t N>
bool parse_value(const std::string& text, std::vector<std::array<double, N>>& out) {
  nlohmann::json j;
  return parse_json(text, j) && parse_lists(j, out);
}
bool parse_value(const std::string& text, std::vector<KeepOutPrism>& out) {
  nlohmann::json j;
  if (!parse_json(text, j)) return false;
  out.assign(j.size(), {});
  for (std::size_t i = 0; i < j.size(); ++i) {
    const nlohmann::json& p = j[i];
    if (!p.is_object() || !p.contains("polygon") || !p.contains("floor_m") || !p.contains("ceiling_m") || p.size() != 3)
      return false;
    if (!p["polygon"].is_array() || !parse_lists(p["polygon"], out[i].polygon)) return false;
    if (!p["floor_m"].is_number() || !p["ceiling_m"].is_number()) return false;
    out[i].floor_m = p["floor_m"].get<double>();
    out[i].ceiling_m = p["ceiling_m"].get<double>();
  }
  return true;
}

template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
bool parse_value(const std::string& text, E& out) {
  std::string name;
  parse_value(text, name);
  for (const auto& [e, n] : enum_names(E{}))
    if (name == n) {
      out = e;
      return true;
    }
  return false;
}
// An unset (scene-derived) value: null, ~ or nothing.
template <class T>
bool parse_value(const std::string& text, std::optional<T>& out) {
  const std::string t = trim(text);
  if (t.empty() || t == "null" || t == "~" || t == "Null" || t == "NULL") {
    out.reset();
    return true;
  }
  T value{};
  if (!parse_value(t, value)) return false;
  out = value;
  return true;
}

const char* type_name(const double&) { return "a number"; }
const char* type_name(const int&) { return "a whole number"; }
const char* type_name(const std::uint64_t&) { return "a non-negative whole number"; }
const char* type_name(const bool&) { return "true or false"; }
const char* type_name(const Vec3&) { return "three numbers [x, y, z]"; }
const char* type_name(const std::string&) { return "a name"; }
const char* type_name(const std::vector<std::array<double, 6>>&) {
  return "a list of boxes [[xmin, ymin, zmin, xmax, ymax, zmax], ...]";
}
const char* type_name(const std::vector<std::array<double, 3>>&) { return "a list of positions [[x, y, z], ...]"; }
const char* type_name(const Ring&) { return "a ring [[x, y], ...] whose last vertex repeats its first"; }
const char* type_name(const std::vector<KeepOutPrism>&) {
  return "a list of {polygon: [[x, y], ...], floor_m: Z, ceiling_m: Z}";
}
template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
std::string type_name(const E&) {
  std::string out;
  for (const auto& [e, n] : enum_names(E{})) out += (out.empty() ? "\"" : " or \"") + std::string(n) + "\"";
  return out;
}
template <class T>
std::string type_name(const std::optional<T>&) {
  return std::string(type_name(T{})) + ", or null to derive it from the cloud";
}

// Shortest text that reads back to the same double.
std::string to_text(double v) {
  if (std::isnan(v)) return ".nan";
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, p) : "0";
}
std::string to_text(int v) { return std::to_string(v); }
std::string to_text(std::uint64_t v) { return std::to_string(v); }
std::string to_text(bool v) { return v ? "true" : "false"; }
// A YAML double-quoted scalar.
std::string to_text(const std::string& v) {
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += hex;
      continue;
    }
    out += c;
  }
  return out + "\"";
}
template <class E, std::enable_if_t<std::is_enum_v<E>, int> = 0>
std::string to_text(E v) {
  return "\"" + std::string(enum_name(v)) + "\"";
}
std::string to_text(const Vec3& v);
nlohmann::json json_value(const KeepOutPrism& p);
template <class T>
std::string to_text(const std::vector<T>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (const T& e : v) {
    if constexpr (std::is_same_v<T, KeepOutPrism>) j.push_back(json_value(e));
    else j.push_back(e);
  }
  return j.dump();
}
template <class T>
std::string to_text(const std::optional<T>& v) {
  return v ? to_text(*v) : "null";
}
std::string to_text(const Vec3& v) {
  std::string out = "[";
  out += to_text(v.x());
  out += ", ";
  out += to_text(v.y());
  out += ", ";
  out += to_text(v.z());
  out += "]";
  return out;
}

// "advanced.<field>" names a knob of the section's advanced map: its <field>, else empty.
std::string advanced_field(const std::string& name) {
  constexpr std::string_view kPrefix = "advanced.";
  return name.rfind(kPrefix, 0) == 0 ? name.substr(kPrefix.size()) : std::string();
}

// A field as typed JSON: numbers, booleans, mode names, [x, y, z], null when unset.
nlohmann::json json_value(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
nlohmann::json json_value(const KeepOutPrism& p) {
  return {{"polygon", p.polygon}, {"floor_m", p.floor_m}, {"ceiling_m", p.ceiling_m}};
}
template <class T>
nlohmann::json json_value(const std::vector<T>& v) {
  return nlohmann::json::parse(to_text(v));
}
template <class T>
nlohmann::json json_value(const T& v) {
  if constexpr (std::is_enum_v<T>) return std::string(enum_name(v));
  else return v;
}
template <class T>
nlohmann::json json_value(const std::optional<T>& v) {
  return v ? json_value(*v) : nlohmann::json(nullptr);
}

// A YAML node as JSON (numbers where a scalar reads as one), for the airspace's nested lists.
nlohmann::json yaml_json(const YAML::Node& node) {
  if (node.IsNull()) return nullptr;
  if (node.IsScalar()) {
    double v = 0.0;
    if (parse_value(node.Scalar(), v) && std::isfinite(v)) return v;
    return node.Scalar();
  }
  nlohmann::json out = node.IsMap() ? nlohmann::json::object() : nlohmann::json::array();
  for (const auto& item : node) {
    if (node.IsMap()) out[item.first.IsScalar() ? item.first.Scalar() : "?"] = yaml_json(item.second);
    else out.push_back(yaml_json(item));
  }
  return out;
}

// Text of a YAML scalar or flow sequence node, for parse_value (a nested sequence as JSON).
std::string node_text(const YAML::Node& node) {
  if (node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) {
    std::string out = "[";
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (!node[i].IsScalar()) return yaml_json(node).dump();
      out += (i ? "," : "") + node[i].Scalar();
    }
    return out + "]";
  }
  return "?";
}

// `suggest`: look for the closest valid key (a config names the first few unknown keys' nearest
// valid ones; past those, a file of garbage would cost an edit distance per key and key).
std::string unknown_key_message(const std::string& key, const std::string& origin, bool suggest = true) {
  // A knob that moved into its section's advanced map: name its new key.
  const auto dot = key.find('.');
  if (dot != std::string::npos) {
    const std::string moved = key.substr(0, dot) + ".advanced" + key.substr(dot);
    const auto keys = config_keys();
    if (std::find(keys.begin(), keys.end(), moved) != keys.end())
      return origin + ": " + key + " is now " + moved + " (a knob no plan should need; set it under " +
             key.substr(0, dot) + ": advanced: if you must)";
  }
  std::string msg = origin + ": unknown key \"" + key + "\"";
  const std::string near = suggest ? closest_key(key) : "";
  if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
  return msg;
}

// Sets `field` from `text` or records a problem naming the key.
template <class T>
void assign(T& field, const std::string& text, const std::string& key, const std::string& origin,
            std::vector<std::string>& problems) {
  T value{};
  if (!parse_value(text, value)) {
    std::string type = type_name(field);
    if (key == "airspace.ceiling_m") type = "a height in metres above home, or null for none";
    problems.push_back(origin + ": " + key + " must be " + type + ", got \"" + trim(text) + "\"");
    return;
  }
  field = value;
}

}  // namespace

std::vector<std::string> config_keys() {
  std::vector<std::string> keys{"seed"};
  PlannerConfig config;
  config.visit_sections([&](const char* section, auto& s) {
    s.visit([&](const char* name, auto&) { keys.push_back(std::string(section) + "." + name); });
  });
  return keys;
}

std::string closest_key(const std::string& key) {
  // No key is near one this long (the longest has 31 characters), and the edit distances to every
  // key cost O(length) each: fuzz_config spent most of its time here.
  constexpr std::size_t kLongestWorthComparing = 48;
  if (key.size() > kLongestWorthComparing) return "";
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& k : config_keys()) {
    // Compare against the whole key and against its field part, so "hfov" finds "camera.hfov_deg".
    const std::string field = k.substr(k.find('.') + 1), last = k.substr(k.rfind('.') + 1);
    const std::size_t d = std::min({edit_distance(key, k), edit_distance(key, field), edit_distance(key, last)});
    if (d < best_d) { best_d = d; best = k; }
  }
  return best_d <= std::max<std::size_t>(3, key.size() / 2) ? best : "";
}

std::map<std::string, std::string> config_values(const PlannerConfig& config_in) {
  PlannerConfig config = config_in;
  std::map<std::string, std::string> out;
  out["seed"] = to_text(config.seed);
  config.visit_sections([&](const char* section, auto& s) {
    s.visit([&](const char* name, auto& field) { out[std::string(section) + "." + name] = to_text(field); });
  });
  return out;
}

nlohmann::json config_json(const PlannerConfig& config_in) {
  PlannerConfig config = config_in;
  nlohmann::json out;
  out["seed"] = config.seed;
  config.visit_sections([&](const char* section, auto& s) {
    s.visit([&](const char* name, auto& field) {
      const std::string advanced = advanced_field(name);
      (advanced.empty() ? out[section][name] : out[section]["advanced"][advanced]) = json_value(field);
    });
  });
  return out;
}

std::string to_yaml(const PlannerConfig& config_in) {
  PlannerConfig config = config_in;
  std::ostringstream y;
  y << "seed: " << config.seed << "\n";
  config.visit_sections([&](const char* section, auto& s) {
    y << section << ":\n";
    bool advanced = false;  // the advanced fields come last, under their own map
    s.visit([&](const char* name, auto& field) {
      const std::string in_advanced = advanced_field(name);
      if (!in_advanced.empty() && !advanced) y << "  advanced:\n";
      advanced = advanced || !in_advanced.empty();
      y << (in_advanced.empty() ? "  " + std::string(name) : "    " + in_advanced) << ": " << to_text(field) << "\n";
    });
  });
  return y.str();
}

void apply_config_text(PlannerConfig& config, const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ": not valid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw InputError(origin + ": expected a mapping of sections (camera:, scene:, ...)");
  std::vector<std::string> problems;
  constexpr std::size_t kSuggestFor = 3;  // problems, beyond which unknown keys get no suggestion
  // "file:line" of a node, for every problem; and where each key was set, for keys set twice
  // (YAML's last one would win silently).
  const auto at = [&](const YAML::Node& n) {
    const int line = n.Mark().line;
    return line >= 0 ? origin + ":" + std::to_string(line + 1) : origin;
  };
  std::map<std::string, int> line_of;
  const auto once = [&](const std::string& key, const YAML::Node& n) {
    const auto [it, fresh] = line_of.emplace(key, n.Mark().line + 1);
    if (!fresh)
      problems.push_back(at(n) + ": " + key + " is set twice (first on line " + std::to_string(it->second) +
                         "); keep one");
    return fresh;
  };
  for (const auto& item : root) {
    const std::string section = item.first.IsScalar() ? item.first.Scalar() : "?";
    if (section == "seed") {
      if (!once("seed", item.first)) continue;
      assign(config.seed, node_text(item.second), "seed", at(item.first), problems);
      continue;
    }
    bool found = false;
    config.visit_sections([&](const char* name, auto& s) {
      if (section != name) return;
      found = true;
      if (!item.second.IsMap()) {
        problems.push_back(at(item.first) + ": section \"" + section + "\" must be a mapping of keys");
        return;
      }
      // The section's keys, with its advanced map's as "advanced.<key>".
      std::vector<std::pair<std::string, std::pair<YAML::Node, YAML::Node>>> entries;
      for (const auto& kv : item.second) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        if (key == "advanced" && kv.second.IsMap()) {
          if (!once(section + ".advanced", kv.first)) continue;
          for (const auto& akv : kv.second)
            entries.push_back({"advanced." + (akv.first.IsScalar() ? akv.first.Scalar() : std::string("?")),
                               {akv.first, akv.second}});
        } else {
          entries.push_back({key, {kv.first, kv.second}});
        }
      }
      for (const auto& entry : entries) {
        const std::string& key = entry.first;  // not a structured binding: clang 14 cannot capture one
        const YAML::Node& key_node = entry.second.first;
        const YAML::Node& value_node = entry.second.second;
        bool known = false;
        s.visit([&](const char* field_name, auto& field) {
          if (key != field_name) return;
          known = true;
          if (!once(section + "." + key, key_node)) return;
          assign(field, node_text(value_node), section + "." + key, at(key_node), problems);
        });
        if (!known)
          problems.push_back(unknown_key_message(section + "." + key, at(key_node), problems.size() < kSuggestFor));
      }
    });
    if (!found) {
      // A section name: the closest section, if one is near (a typo such as "cameras").
      std::string near, all;
      std::size_t near_d = 3;
      config.visit_sections([&](const char* name, auto&) {
        const std::size_t d = edit_distance(section, name);
        if (d < near_d) near_d = d, near = name;
        all += std::string(all.empty() ? "" : ", ") + name;
      });
      problems.push_back(at(item.first) + ": unknown section \"" + section + "\"" +
                         (near.empty() ? "; the sections are " + all + " (and the key seed)"
                                       : "; did you mean \"" + near + "\"?"));
    }
  }
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

void apply_config_file(PlannerConfig& config, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the config file; check the path");
  std::ostringstream text;
  text << in.rdbuf();
  apply_config_text(config, text.str(), path);
}

void apply_override(PlannerConfig& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ConfigError({"--set " + assignment + ": expected key=value, for example camera.hfov_deg=60"});
  const std::string key = trim(assignment.substr(0, eq));
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> problems;
  const std::string origin = "--set";
  bool known = false;
  if (key == "seed") {
    known = true;
    assign(config.seed, value, key, origin, problems);
  }
  config.visit_sections([&](const char* section, auto& s) {
    s.visit([&](const char* name, auto& field) {
      if (key != std::string(section) + "." + name) return;
      known = true;
      assign(field, value, key, origin, problems);
    });
  });
  if (!known) problems.push_back(unknown_key_message(key, origin));
  if (!problems.empty()) throw ConfigError(std::move(problems));
}

}  // namespace fcplan::io
