#pragma once
// Output files appear whole or not at all: written under a temporary name in the same directory, flushed,
// then renamed over the final name (rename is atomic within a file system). A run killed midway leaves
// at most a temporary file, never a half-written output. A set of files (a run's summary.json, episodes.csv
// and trajectory.csv) is written the same way as one: every file to its temporary first, and only when all
// of them are written are they renamed into place, so a full disk leaves the set as it was.
//
// Only regular files are replaced: a path that exists as anything else (a directory, a device, a FIFO, a
// socket; followed through symbolic links) is refused and left untouched, since renaming a file over a
// device node would replace the device (as root, /dev/full became a regular file).

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace uavsim {

/// "a directory", "a character device", "a block device", "a FIFO", "a socket" if `path` exists (following
/// symbolic links) and is not a regular file; "" if it is a regular file or does not exist.
std::string non_regular_file_kind(const std::filesystem::path& path);

/// Throws InputError naming `what` (the option or the file) and the kind if `path` exists and is not a
/// regular file (non_regular_file_kind); `path` is left untouched.
void check_replaceable_file(const std::filesystem::path& path, const std::string& what);

/// Writes `content` to `path` atomically. Throws std::runtime_error naming the path on failure (an
/// InputError if `path` is not a regular file), leaving `path` as it was.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// One file of a set: where it goes and what it holds.
struct OutputFile {
  std::filesystem::path path;  ///< its final name
  std::string content;         ///< what it holds
};

/// Writes every file of `files` atomically, as one: the missing directories on their paths are created,
/// every file is written to a temporary beside its final name, and only then are the temporaries renamed
/// into place. On a failure before the renames (a full disk, a path that is not a regular file), every
/// temporary and every directory this call created is removed, the files that were there are left as they
/// were, and it throws as write_file_atomically does (one message naming the file).
void write_files_atomically(const std::vector<OutputFile>& files);

/// Fails early (InputError naming `option`), before long work, if nothing could be written into `dir` (which
/// may not exist yet) at the end: `dir` or its nearest existing ancestor is not a directory in which a file
/// or a directory can be created (tried, and removed at once), or one of `files` (names under `dir`, such as
/// "summary.json" or "checkpoints/best.json") exists and is not a regular file (check_replaceable_file).
void check_output_dir(const std::filesystem::path& dir, const std::string& option,
                      const std::vector<std::string>& files = {});

/// The same for an output file `path`: its directory must exist (it is not created) and take new files,
/// and `path`, if it exists, must be a regular file.
void check_output_file(const std::filesystem::path& path, const std::string& option);

}  // namespace uavsim
