#pragma once
// The replay page of a run (`uavsim view`, `uavsim --output=DIR --view`; docs/view.md): one self-contained
// HTML file that replays the evaluation (or the rounds of a mission) from the run's output files alone,
// summary.json and trajectory.csv. The page's script and style are src/cli/replay.html, embedded at build
// time; the timeline it plays (where each UAV is, what state each node is in, from when) is worked out
// here and embedded in the page as JSON.

#include <filesystem>
#include <string>

namespace uavsim {

/// The page replaying the run whose outputs are in `output_dir`. InputError (one line, naming the file and
/// the line or key) if the directory is missing or is not a uavsim run's output.
std::string replay_page(const std::filesystem::path& output_dir);

/// Writes replay_page(output_dir) to `html` atomically.
void write_replay_page(const std::filesystem::path& output_dir, const std::filesystem::path& html);

}  // namespace uavsim
