#pragma once
// Configuration as a flat map from dotted keys ("controller.rate_hz") to YAML values, each value
// remembering where it came from (file and line, or the --set flag / campaign entry), so that
// every error can name the file, the line and the key.
//
// Files are merged in order, later ones overriding earlier ones; sequences and scalars are
// leaves, maps are descended into. Validation against the schema happens in bench_config.
#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace hilbench::server {

/// Where a value came from: "config/bench.yaml:12" or "--set".
struct ConfigSource {
  std::string file;
  int line = 0;  ///< 1-based; 0 when there is no line (command line)
  std::string describe() const;
};

/// An error in user input, already formatted as one line: "<where>: <key>: <what is wrong>".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads and parses a YAML file; ConfigError names the file (and the line of a syntax error).
/// `what` says what the file is, for the message ("campaign file").
YAML::Node load_yaml_file(const std::string& path, const std::string& what);

struct ConfigEntry {
  YAML::Node value;
  ConfigSource source;
};

class ConfigTree {
 public:
  /// Merges every leaf of a YAML file; throws ConfigError on unreadable files or bad YAML.
  void merge_file(const std::string& path);
  /// Merges the leaves of an already-parsed map node (a campaign's "set:" block, whose keys may
  /// themselves be dotted), prefixing nothing.
  void merge_node(const YAML::Node& map, const std::string& file);
  /// Takes every entry of another tree, overriding equal keys (sources kept).
  void merge_tree(const ConfigTree& other);
  /// Applies "key=value" from the command line; the value is parsed as YAML ("[1, 2, 3]" works).
  void apply_assignment(const std::string& assignment, const std::string& origin = "--set");

  const std::map<std::string, ConfigEntry>& entries() const { return entries_; }
  const ConfigEntry* find(const std::string& key) const;

 private:
  void put(const std::string& key, ConfigEntry entry);
  void merge_leaves(const YAML::Node& node, const std::string& prefix, const std::string& file,
                    std::set<std::string>& merged_keys);
  std::map<std::string, ConfigEntry> entries_;
};

}  // namespace hilbench::server
