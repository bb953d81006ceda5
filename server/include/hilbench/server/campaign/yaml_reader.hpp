#pragma once
// Reading hand-written YAML with errors that name file, line and key: the helpers the campaign
// readers share. Every function throws ConfigError "file:line: <path>: what is wrong", where
// path is the key's place in the document, e.g. "runs[2].steps[0].checks[1].limit".
#include <initializer_list>
#include <optional>
#include <string>

#include "hilbench/server/config_tree.hpp"

namespace hilbench::server::campaign {

class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  /// "file:line" of a node (1-based line).
  std::string at(const YAML::Node& node) const;
  /// "file:line" of map's key (its value may be null and then has no place of its own).
  std::string key_at(const YAML::Node& map, const std::string& key) const;
  int line_of(const YAML::Node& node) const { return node.Mark().line + 1; }

  /// Throws naming the first key of map not in allowed (listing the allowed ones), or a key
  /// that appears twice.
  void reject_unknown(const YAML::Node& map, std::initializer_list<const char*> allowed,
                      const std::string& path) const;
  void require_map(const YAML::Node& node, const std::string& path, const char* what) const;

  std::string text(const YAML::Node& map, const char* key, const std::string& path,
                   bool required = false) const;
  /// A finite number in [min, max]; nullopt when absent and not required.
  std::optional<double> number(const YAML::Node& map, const char* key, const std::string& path,
                               double min, double max, bool required = false) const;
  double number_node(const YAML::Node& node, const std::string& path, double min, double max) const;
  bool boolean(const YAML::Node& map, const char* key, const std::string& path,
               bool fallback) const;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& what) const;

 private:
  std::string file_;
};

/// 1-64 characters of a-z 0-9 _ - (names of campaigns, runs and steps: they name folders).
bool is_safe_name(const std::string& name);

}  // namespace hilbench::server::campaign
