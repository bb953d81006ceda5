#include "hilbench/dds/security.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace hilbench::dds {

namespace {

// "file://" + the absolute path: the only URI scheme the builtin plugins read files with.
std::string file_uri(const char* option, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) {
    throw std::runtime_error(std::string("DDS security: ") + option +
                             " is not set (needed when security is enabled)");
  }
  std::error_code error;
  const fs::path absolute = fs::absolute(path, error);
  if (error || !fs::exists(absolute, error)) {
    throw std::runtime_error(std::string("DDS security: ") + option + " file " + path +
                             " does not exist");
  }
  if (!fs::is_regular_file(absolute, error) || !std::ifstream(absolute).good()) {
    throw std::runtime_error(std::string("DDS security: ") + option + " file " + path +
                             " cannot be read");
  }
  return "file://" + absolute.lexically_normal().string();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> security_properties(
    const DdsSecurityOptions& options) {
  if (!options.enabled) {
    return {};
  }
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", file_uri("identity_ca", options.identity_ca)},
      {auth + "identity_certificate",
       file_uri("identity_certificate", options.identity_certificate)},
      {auth + "private_key", file_uri("private_key", options.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", file_uri("permissions_ca", options.permissions_ca)},
      {access + "governance", file_uri("governance", options.governance)},
      {access + "permissions", file_uri("permissions", options.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace hilbench::dds
