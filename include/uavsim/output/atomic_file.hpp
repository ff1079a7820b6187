#pragma once
// Output files appear whole or not at all: written under a temporary name in the same directory, flushed,
// then renamed over the final name (rename is atomic within a file system). A run killed midway leaves
// at most a temporary file, never a half-written output.

#include <filesystem>
#include <string_view>

namespace uavsim {

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace uavsim
