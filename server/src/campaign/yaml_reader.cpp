#include "hilbench/server/campaign/yaml_reader.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace hilbench::server::campaign {
namespace {
std::string show(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}
}  // namespace

std::string YamlReader::at(const YAML::Node& node) const {
  return file_ + ":" + std::to_string(line_of(node));
}

std::string YamlReader::key_at(const YAML::Node& map, const std::string& key) const {
  if (map.IsMap()) {
    for (const auto& item : map) {
      if (item.first.Scalar() == key) return at(item.first);
    }
  }
  return at(map);
}

void YamlReader::fail(const YAML::Node& node, const std::string& path,
                      const std::string& what) const {
  throw ConfigError(at(node) + ": " + path + ": " + what);
}

void YamlReader::reject_unknown(const YAML::Node& map, std::initializer_list<const char*> allowed,
                                const std::string& path) const {
  std::set<std::string> seen;
  for (const auto& item : map) {
    const std::string key = item.first.Scalar();
    const std::string where = path.empty() ? key : path + "." + key;
    if (!seen.insert(key).second) fail(item.first, where, "appears twice");
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(item.first, where, "unknown field (expected one of " + list + ")");
    }
  }
}

void YamlReader::require_map(const YAML::Node& node, const std::string& path,
                             const char* what) const {
  if (!node.IsMap()) fail(node, path, std::string("expected ") + what);
}

std::string YamlReader::text(const YAML::Node& map, const char* key, const std::string& path,
                             bool required) const {
  const YAML::Node node = map[key];
  const std::string where = path.empty() ? key : path + "." + key;
  if (!node || node.IsNull()) {
    if (required) throw ConfigError(key_at(map, key) + ": " + where + ": required");
    return {};
  }
  if (!node.IsScalar()) fail(node, where, "expected text");
  return node.Scalar();
}

double YamlReader::number_node(const YAML::Node& node, const std::string& path, double min,
                               double max) const {
  if (!node.IsScalar()) fail(node, path, "expected a number");
  const std::string& s = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) {
    fail(node, path, "'" + s + "' is not a finite number");
  }
  if (v < min || v > max) {
    fail(node, path, show(v) + " is outside [" + show(min) + ", " + show(max) + "]");
  }
  return v;
}

std::optional<double> YamlReader::number(const YAML::Node& map, const char* key,
                                         const std::string& path, double min, double max,
                                         bool required) const {
  const YAML::Node node = map[key];
  const std::string where = path.empty() ? key : path + "." + key;
  if (!node || node.IsNull()) {
    if (required) throw ConfigError(key_at(map, key) + ": " + where + ": required");
    return std::nullopt;
  }
  return number_node(node, where, min, max);
}

bool YamlReader::boolean(const YAML::Node& map, const char* key, const std::string& path,
                         bool fallback) const {
  const YAML::Node node = map[key];
  if (!node || node.IsNull()) return fallback;
  const std::string where = path.empty() ? key : path + "." + key;
  if (!node.IsScalar()) fail(node, where, "expected true or false");
  const std::string& s = node.Scalar();
  if (s == "true") return true;
  if (s == "false") return false;
  fail(node, where, "'" + s + "' is not true or false");
}

bool is_safe_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace hilbench::server::campaign
