#pragma once
/// \file
/// Atomic writes for results and checkpoints: the data goes to a temporary file in
/// the same directory, is flushed to disk, then renamed over the target, so a kill
/// at any moment leaves either the old file or the new one, never a torn one.

#include <filesystem>
#include <string>
#include <string_view>

namespace pqrl {

/// Writes `contents` to `path` atomically, creating parent directories.
/// Throws std::runtime_error naming the path when any step fails.
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

/// Whole contents of `path`; throws std::runtime_error naming the path when unreadable.
std::string read_file(const std::filesystem::path& path);

}  // namespace pqrl
