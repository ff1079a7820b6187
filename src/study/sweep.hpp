#pragma once
// A sweep: every combination of scenario files, named cases, varied keys and seeds, each run as its own
// uavsim process (one SimGrid engine per process) writing into its own directory:
//
//   SWEEP/runs/<combination>/seed-<s>/   command.txt (what the run is), log.txt (its stderr and stdout),
//                                         exit_status, and uavsim's summary.json, episodes.csv, trajectory.csv
//   SWEEP/jobs.txt                       one shell command per run that this invocation runs
//   SWEEP/sweep.json                     the sweep's spec and its runs
//   SWEEP/runs.csv, SWEEP/summary.csv    the gathered results (gather.hpp)
//
// A run is complete when its command.txt is the one this sweep would write and its three outputs are
// there (uavsim writes them last, atomically, only on success); re-running a sweep redoes only the
// others. docs/studies.md describes the layout, the resume rule and the files.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace uavsim {

/// One varied key and its values: --vary revenue.w1=30,300,3000.
struct SweepDimension {
  std::string key;
  std::vector<std::string> values;
};

/// A named set of overrides taken together: --case DQL1:revenue.w1=30000.
struct SweepCase {
  std::string name;
  std::vector<std::string> overrides;  ///< "key=value"
};

struct SweepSpec {
  std::vector<std::string> scenarios;     ///< scenario files; empty: uavsim's embedded default
  std::vector<SweepCase> cases;           ///< empty: no cases
  std::vector<SweepDimension> vary;       ///< cartesian product, in this order
  std::vector<std::uint64_t> seeds;       ///< empty: each scenario's own seed
  std::vector<std::string> run_args;      ///< passed to every run (--training.episodes=800, --cfg=...)
  std::filesystem::path output_dir;
  std::filesystem::path uavsim;           ///< the binary that runs; absolute
};

/// One run of a sweep.
struct SweepRun {
  std::string combination;    ///< its label, also its directory under runs/
  std::string scenario;       ///< the scenario file as given ("" for the embedded default)
  std::string case_name;      ///< "" without cases
  std::vector<std::string> values;  ///< the value of each SweepSpec::vary key
  std::optional<std::uint64_t> seed;  ///< from --seeds; empty: the scenario's own
  std::uint64_t effective_seed = 0;   ///< the seed it runs with
  std::vector<std::string> args;      ///< uavsim's arguments (without the binary)
  std::filesystem::path dir;          ///< absolute
  std::string command;                ///< the whole command line, shell-quoted
  std::string spec;                   ///< what command.txt holds: the command and the scenario's content hash
};

/// Parses "1-10", "1,3,5-7" (InputError on anything else, naming the text).
std::vector<std::uint64_t> parse_seed_list(const std::string& text);
/// Parses "key=v1,v2,...".
SweepDimension parse_dimension(const std::string& text);
/// Parses "NAME:key=value[,key=value...]".
SweepCase parse_case(const std::string& text);

/// Every run of `spec`, in order (scenario, case, varied keys, seed), each checked as uavsim checks it
/// before it starts: its command line parsed, and (once per combination) its decision problem and each of
/// its policies built with their options. A bad key or value is an InputError naming the run and the key,
/// before anything runs.
std::vector<SweepRun> plan_sweep(const SweepSpec& spec);

/// True if `run` has its outputs, its command.txt matches and its summary.json does not say it was
/// interrupted (the resume rule).
bool run_complete(const SweepRun& run);

/// Clears what an earlier attempt left in the run's directory and writes its command.txt.
void prepare_run(const SweepRun& run);

/// The shell command that runs `run`, logs into its log.txt and records its exit status.
std::string job_line(const SweepRun& run);

/// Writes SWEEP/sweep.json (atomically).
void write_sweep_json(const SweepSpec& spec, const std::vector<SweepRun>& runs);

/// The Slurm batch script that runs `runs` as a job array, one task per run. `sbatch_options` are extra
/// "#SBATCH" options ("--partition=short", "--time=00:10:00").
std::string slurm_script(const SweepSpec& spec, const std::vector<const SweepRun*>& runs,
                         const std::vector<std::string>& sbatch_options);

/// Why `run` is not complete, for the failure report: its exit status and the start of its log.
std::string failure_report(const SweepRun& run);

}  // namespace uavsim
