#include "hilbench/server/dds_security_config.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "hilbench/server/config_tree.hpp"

namespace hilbench::server {

namespace {

std::string checked_file(const std::string& key, const std::string& config_dir,
                         const std::string& path) {
  namespace fs = std::filesystem;
  const std::string resolved = resolve_in_config_dir(config_dir, path);
  std::error_code error;
  if (!fs::exists(resolved, error)) {
    throw ConfigError(key + ": file " + resolved + " does not exist");
  }
  if (!fs::is_regular_file(resolved, error) || !std::ifstream(resolved).good()) {
    throw ConfigError(key + ": file " + resolved + " cannot be read");
  }
  return resolved;
}

}  // namespace

dds::DdsParticipantOptions dds_participant_options(const DdsConfig& config,
                                                   const std::string& config_dir) {
  dds::DdsParticipantOptions options;
  const DdsSecurityConfig& in = config.security;
  if (!in.enabled) {
    return options;
  }
  dds::DdsSecurityOptions& out = options.security;
  out.enabled = true;
  out.identity_ca = checked_file("dds.security.identity_ca", config_dir, in.identity_ca);
  out.identity_certificate =
      checked_file("dds.security.identity_certificate", config_dir, in.identity_certificate);
  out.private_key = checked_file("dds.security.private_key", config_dir, in.private_key);
  out.permissions_ca = checked_file("dds.security.permissions_ca", config_dir, in.permissions_ca);
  out.governance = checked_file("dds.security.governance", config_dir, in.governance);
  out.permissions = checked_file("dds.security.permissions", config_dir, in.permissions);
  return options;
}

}  // namespace hilbench::server
