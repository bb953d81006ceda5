#pragma once
// dds.security.* of the configuration as the options a DdsParticipant is made with
// (docs/dds-security.md): relative paths resolved against the config directory, and, when
// security is enabled, every file checked: a missing or unreadable one throws ConfigError naming
// the key and the file ("dds.security.governance: file /etc/x/governance.p7s does not exist").
// Security off: default options, no file is looked at.
#include <string>

#include "hilbench/dds/security.hpp"
#include "hilbench/server/bench_config.hpp"

namespace hilbench::server {

dds::DdsParticipantOptions dds_participant_options(const DdsConfig& config,
                                                   const std::string& config_dir);

}  // namespace hilbench::server
