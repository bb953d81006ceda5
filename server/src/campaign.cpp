#include "hilbench/server/campaign.hpp"

#include <set>

#include "hilbench/server/campaign/yaml_reader.hpp"

namespace hilbench::server {
namespace {

std::string at(const std::string& file, const YAML::Node& node) {
  return file + ":" + std::to_string(node.Mark().line + 1);
}

// "file:line" of a key of a map (its value may be null and then has no position of its own).
std::string key_at(const std::string& file, const YAML::Node& map, const std::string& key) {
  for (const auto& item : map) {
    if (item.first.Scalar() == key) return at(file, item.first);
  }
  return file;
}

std::string scalar(const std::string& file, const YAML::Node& parent, const char* key) {
  const YAML::Node node = parent[key];
  if (!node) return {};
  if (!node.IsScalar()) throw ConfigError(at(file, node) + ": " + key + ": expected text");
  return node.Scalar();
}

void reject_unknown(const std::string& file, const YAML::Node& map,
                    const std::set<std::string>& allowed, const std::string& where) {
  std::set<std::string> seen;
  for (const auto& item : map) {
    const std::string key = item.first.Scalar();
    if (!seen.insert(key).second) {
      throw ConfigError(at(file, item.first) + ": " + where + key + ": appears twice");
    }
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(at(file, item.first) + ": " + where + key + ": unknown field (expected " +
                        list + ")");
    }
  }
}

}  // namespace

Campaign load_campaign(const std::string& path, const ConfigTree& base,
                       const std::vector<std::string>& cli_assignments) {
  const YAML::Node root = load_yaml_file(path, "campaign file");
  if (!root.IsMap())
    throw ConfigError(path + ":1: a campaign file is a map with 'campaign' and 'runs'");
  reject_unknown(path, root, {"campaign", "description", "defaults", "runs"}, "");

  Campaign c;
  c.file = path;
  c.name = scalar(path, root, "campaign");
  if (!campaign::is_safe_name(c.name)) {
    const std::string where = root["campaign"] ? key_at(path, root, "campaign") : path + ":1";
    throw ConfigError(where + ": campaign: the name must be 1-64 characters of a-z 0-9 _ -");
  }
  c.description = scalar(path, root, "description");
  c.defaults = root["defaults"] ? root["defaults"] : YAML::Node(YAML::NodeType::Map);
  if (!c.defaults.IsMap())
    throw ConfigError(at(path, c.defaults) + ": defaults: expected a map of key: value");

  const YAML::Node runs = root["runs"];
  if (!runs || !runs.IsSequence() || runs.size() == 0) {
    throw ConfigError(key_at(path, root, "runs") + ": runs: expected a non-empty list of runs");
  }
  std::set<std::string> names;
  for (const YAML::Node& node : runs) {
    if (!node.IsMap()) throw ConfigError(at(path, node) + ": runs: each run is a map with a name");
    reject_unknown(path, node, {"name", "description", "figure", "set"}, "run field ");
    CampaignRun run;
    run.name = scalar(path, node, "name");
    if (!campaign::is_safe_name(run.name)) {
      throw ConfigError(at(path, node) + ": name: '" + run.name +
                        "' must be 1-64 characters of a-z 0-9 _ - (it names the output folder)");
    }
    if (!names.insert(run.name).second) {
      throw ConfigError(at(path, node) + ": name: run '" + run.name + "' appears twice");
    }
    run.description = scalar(path, node, "description");
    run.figure = scalar(path, node, "figure");
    run.set = node["set"] ? node["set"] : YAML::Node(YAML::NodeType::Map);
    if (!run.set.IsMap()) {
      // A null node (`set:` with nothing after it) has no position of its own: use the run's.
      throw ConfigError(key_at(path, node, "set") + ": set: expected a map of key: value");
    }
    c.runs.push_back(run);
  }
  for (const CampaignRun& run : c.runs) {
    try {
      (void)build_bench_config(run_tree(base, c, run, cli_assignments));
    } catch (const ConfigError& e) {
      throw ConfigError(std::string(e.what()) + " (in run '" + run.name + "')");
    }
  }
  return c;
}

ConfigTree run_tree(const ConfigTree& base, const Campaign& campaign, const CampaignRun& run,
                    const std::vector<std::string>& cli_assignments) {
  ConfigTree tree = base;
  tree.merge_node(campaign.defaults, campaign.file);
  tree.merge_node(run.set, campaign.file);
  for (const std::string& assignment : cli_assignments) tree.apply_assignment(assignment);
  return tree;
}

}  // namespace hilbench::server
