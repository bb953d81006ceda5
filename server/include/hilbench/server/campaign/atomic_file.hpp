#pragma once
// Whole-file writes that a reader never sees half done: the text goes to PATH.tmp, is fsynced,
// and is renamed over PATH (then the directory is fsynced so the rename survives a power cut).
// A process killed at any moment leaves either the old PATH or the new one, and at worst a
// stale PATH.tmp that the next write replaces.
#include <string>
#include <string_view>

namespace hilbench::server::campaign {

/// Replaces path with contents; throws std::runtime_error naming the path and the reason.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace hilbench::server::campaign
