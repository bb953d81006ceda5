#pragma once
// SHA-256 of a file's bytes (OpenSSL's EVP API), so that a results store names exactly which
// campaign file it ran.
#include <string>

namespace hilbench::server::campaign {

/// 64 lowercase hex digits, as sha256sum prints them; throws std::runtime_error naming the path
/// when the file cannot be read.
std::string sha256_file_hex(const std::string& path);

}  // namespace hilbench::server::campaign
