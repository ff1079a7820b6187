#pragma once
// Where a sweep's runs execute: on this machine through GNU parallel, or on a cluster through Slurm.
// Both take the same job lines (sweep.hpp: job_line), one uavsim process per run.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace uavsim {

/// Called about ten times a second while runs execute (to redraw a progress display).
using PollCallback = std::function<void()>;

/// Runs each line of `job_file` as a shell command through GNU parallel, `jobs` at a time, with its job
/// log in `joblog`. Returns parallel's exit status (the number of failed jobs, up to 100). Throws
/// std::runtime_error if parallel cannot be started.
int run_gnu_parallel(const std::filesystem::path& job_file, const std::filesystem::path& joblog, int jobs,
                     const PollCallback& poll);

/// Submits `script` with sbatch and returns the job id. Throws std::runtime_error with sbatch's message.
std::string slurm_submit(const std::filesystem::path& script);

/// Waits until Slurm job `job_id` (an array) has left the queue, asking squeue every `interval_s`.
void slurm_wait(const std::string& job_id, double interval_s, const PollCallback& poll);

}  // namespace uavsim
