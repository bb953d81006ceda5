#include "hilbench/server/config_tree.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace hilbench::server {

std::string ConfigSource::describe() const {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  if (std::filesystem::is_directory(path)) {
    throw ConfigError(path + ": is a directory, expected a " + what);
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the " + what + " for reading");
  std::stringstream text;
  text << in.rdbuf();
  try {
    return YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

void ConfigTree::merge_file(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "file");
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw ConfigError(path + ":1: the top level must be a map of sections");
  std::set<std::string> merged;
  merge_leaves(root, "", path, merged);
}

void ConfigTree::merge_node(const YAML::Node& map, const std::string& file) {
  if (!map.IsMap()) {
    throw ConfigError(file + ":" + std::to_string(map.Mark().line + 1) +
                      ": expected a map of key: value");
  }
  std::set<std::string> merged;
  merge_leaves(map, "", file, merged);
}

void ConfigTree::merge_leaves(const YAML::Node& node, const std::string& prefix,
                              const std::string& file, std::set<std::string>& merged_keys) {
  std::set<std::string> seen;  // YAML forbids duplicate keys; yaml-cpp keeps both silently
  for (const auto& item : node) {
    const int line = item.first.Mark().line + 1;
    if (!item.first.IsScalar()) {
      throw ConfigError(file + ":" + std::to_string(line) + ": keys must be plain names");
    }
    const std::string key =
        prefix.empty() ? item.first.Scalar() : prefix + "." + item.first.Scalar();
    if (!seen.insert(item.first.Scalar()).second) {
      throw ConfigError(file + ":" + std::to_string(line) + ": " + key + ": appears twice");
    }
    if (item.second.IsMap()) {
      merge_leaves(item.second, key, file, merged_keys);
    } else if (item.second.IsNull()) {
      throw ConfigError(file + ":" + std::to_string(line) + ": " + key + ": has no value");
    } else {
      // The same leaf reached twice in one file, e.g. as "a.b: 1" and as "a: {b: 2}".
      if (!merged_keys.insert(key).second) {
        throw ConfigError(file + ":" + std::to_string(line) + ": " + key +
                          ": set twice in this file (also at line " +
                          std::to_string(entries_.at(key).source.line) + ")");
      }
      put(key, ConfigEntry{item.second, ConfigSource{file, line}});
    }
  }
}

void ConfigTree::merge_tree(const ConfigTree& other) {
  for (const auto& [key, entry] : other.entries_) put(key, entry);
}

void ConfigTree::apply_assignment(const std::string& assignment, const std::string& origin) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ConfigError(origin + " " + assignment +
                      ": expected key=value, e.g. controller.rate_hz=500");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + " " + key + ": cannot parse value '" + text + "': " + e.msg);
  }
  if (value.IsNull()) throw ConfigError(origin + " " + key + ": has no value");
  if (value.IsMap()) throw ConfigError(origin + " " + key + ": set one leaf key at a time");
  put(key, ConfigEntry{value, ConfigSource{origin + " " + assignment, 0}});
}

void ConfigTree::put(const std::string& key, ConfigEntry entry) {
  // Never assign over a stored entry: YAML::Node::operator= rewrites the node it refers to,
  // which other trees copied from this one share.
  entries_.erase(key);
  entries_.emplace(key, std::move(entry));
}

const ConfigEntry* ConfigTree::find(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : &it->second;
}

}  // namespace hilbench::server
