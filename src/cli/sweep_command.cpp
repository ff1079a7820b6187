// uavsim sweep: plans the runs, runs the ones not yet complete (GNU parallel here, or a Slurm job array),
// reports every failed run with its command and its error, and gathers the results.

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "plugins.hpp"
#include "progress.hpp"
#include "study/engines.hpp"
#include "study/gather.hpp"
#include "study/sweep.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/errors.hpp"

namespace uavsim {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// The usage text as it prints, in a raw literal.
constexpr const char* kSweepUsage = R"usage(usage: uavsim sweep [SCENARIO.ini ...] --output=DIR [--vary KEY=V1,V2,...]... [--case NAME:KEY=V[,KEY=V...]]...
                    [--seeds=LIST] [--jobs=N] [--engine=parallel|slurm] [--submit] [--sbatch=OPTION]...
                    [--gather-only] [--quiet] [--key=value ...]

Runs every combination of the scenario files, the cases, the --vary values and the seeds as its own uavsim
process, each writing into DIR/runs/<combination>/seed-<s>/, then gathers the results into DIR/runs.csv
(one row per run and policy) and DIR/summary.csv (mean and 95% confidence interval per combination,
policy and metric). Runs already complete are not run again. Any other --key=value (a scenario key, --cfg=)
goes to every run. docs/studies.md has the details.

)usage";

po::options_description sweep_options() {
  po::options_description o("Sweep options");
  o.add_options()("output", po::value<std::string>(), "the sweep's directory (required)")(
      "vary", po::value<std::vector<std::string>>(), "KEY=V1,V2,...: a scenario key and its values; several --vary "
                                                     "make a cartesian product")(
      "case", po::value<std::vector<std::string>>(),
      "NAME:KEY=V[,KEY=V...]: a named set of overrides; the cases are another dimension")(
      "seeds", po::value<std::string>(), "LIST: seeds to run each combination with, e.g. 1-10 or 1,3,5-7 (default: the "
                                         "scenario's seed)")(
      "jobs", po::value<std::string>(), "N: runs at a time through GNU parallel (default: the number of cores)")(
      "engine", po::value<std::string>(), "parallel (default: GNU parallel on this machine) or slurm (write "
                                          "DIR/slurm.sh, a job array)")(
      "submit", "with --engine=slurm: submit the array with sbatch, wait for it, and gather")(
      "sbatch", po::value<std::vector<std::string>>(), "OPTION: an extra #SBATCH line for slurm.sh, e.g. "
                                                       "--sbatch=--partition=short")(
      "gather-only", "run nothing: check that every run is complete and gather")(
      "uavsim", po::value<std::string>(), "PATH: the uavsim binary the runs use (default: this one)")(
      "quiet", "no progress bar or informational messages")("help", "this help")(
      "scenario", po::value<std::vector<std::string>>(), "scenario files (positional)");
  return o;
}

int positive_integer(const std::string& option, const std::string& text) {
  std::size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || value < 1) throw InputError("--" + option + "=" + text + ": must be a positive integer");
  return value;
}

fs::path this_executable() {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the uavsim binary (/proc/self/exe): " + ec.message());
  return self;
}

struct SweepCommand {
  SweepSpec spec;
  std::string engine = "parallel";
  bool submit = false;
  bool gather_only = false;
  bool quiet = false;
  int jobs = 1;
  bool jobs_given = false;  ///< --jobs on the command line (else the number of cores)
  std::vector<std::string> sbatch_options;
};

SweepCommand parse(const std::vector<std::string>& args) {
  po::positional_options_description positional;
  positional.add("scenario", -1);
  const SubcommandLine line = parse_subcommand_line(args, sweep_options(), positional);
  const po::variables_map& vm = line.options;
  SweepCommand c;
  if (!vm.count("output") || vm["output"].as<std::string>().empty()) throw InputError("--output=DIR is required");
  c.spec.output_dir = fs::absolute(vm["output"].as<std::string>()).lexically_normal();
  check_output_dir(c.spec.output_dir, "--output=" + vm["output"].as<std::string>(),
                   {"sweep.json", "jobs.txt", "joblog.txt", "slurm.sh", "runs.csv", "summary.csv"});
  if (vm.count("scenario")) c.spec.scenarios = vm["scenario"].as<std::vector<std::string>>();
  for (const std::string& scenario : c.spec.scenarios) {
    if (!fs::is_regular_file(scenario)) throw InputError("cannot read scenario file '" + scenario + "'");
  }
  if (vm.count("vary")) {
    for (const std::string& v : vm["vary"].as<std::vector<std::string>>()) c.spec.vary.push_back(parse_dimension(v));
  }
  if (vm.count("case")) {
    for (const std::string& v : vm["case"].as<std::vector<std::string>>()) c.spec.cases.push_back(parse_case(v));
  }
  if (vm.count("seeds")) c.spec.seeds = parse_seed_list(vm["seeds"].as<std::string>());
  c.jobs_given = vm.count("jobs") > 0;
  c.jobs = vm.count("jobs") ? positive_integer("jobs", vm["jobs"].as<std::string>())
                            : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (vm.count("engine")) c.engine = vm["engine"].as<std::string>();
  if (c.engine != "parallel" && c.engine != "slurm") {
    throw InputError("--engine=" + c.engine + ": must be parallel or slurm");
  }
  c.submit = vm.count("submit") > 0;
  if (c.submit && c.engine != "slurm") throw InputError("--submit needs --engine=slurm");
  if (vm.count("sbatch")) c.sbatch_options = vm["sbatch"].as<std::vector<std::string>>();
  c.gather_only = vm.count("gather-only") > 0;
  c.quiet = vm.count("quiet") > 0;
  if (vm.count("uavsim")) {
    c.spec.uavsim = fs::absolute(vm["uavsim"].as<std::string>()).lexically_normal();
    if (::access(c.spec.uavsim.c_str(), X_OK) != 0) throw InputError("--uavsim=" + c.spec.uavsim.string() + ": not an executable");
  } else {
    c.spec.uavsim = this_executable();
  }
  c.spec.run_args = line.pass_through;
  // The runs' plugins are loaded here too, so that their policies and keys pass the check of every run.
  std::vector<std::string> plugin_args = line.pass_through;
  cli::load_plugins(plugin_args);
  return c;
}

/// How many of `runs` have recorded an exit status (finished, well or not).
long finished_count(const std::vector<const SweepRun*>& runs) {
  long n = 0;
  for (const SweepRun* run : runs) {
    std::error_code ec;
    if (fs::exists(run->dir / "exit_status", ec)) ++n;
  }
  return n;
}

int report_and_gather(const SweepCommand& c, const std::vector<SweepRun>& runs) {
  std::vector<const SweepRun*> failed;
  for (const SweepRun& run : runs) {
    if (!run_complete(run)) failed.push_back(&run);
  }
  if (!failed.empty()) {
    for (const SweepRun* run : failed) std::cerr << "uavsim sweep: " << failure_report(*run) << "\n";
    // A table that silently lacked runs would mislead: the gathered files go until every run is there.
    fs::remove(c.spec.output_dir / "runs.csv");
    fs::remove(c.spec.output_dir / "summary.csv");
    std::cerr << "uavsim sweep: " << failed.size() << " of " << runs.size()
              << " runs incomplete; nothing gathered. Running the same command again redoes only those.\n";
    return 1;
  }
  const std::vector<GatheredRow> rows = gather_runs(runs);
  write_gathered(c.spec, rows);
  std::cout << summary_table(rows);
  if (!c.quiet) {
    std::cerr << "uavsim sweep: " << runs.size() << " runs gathered into " << (c.spec.output_dir / "runs.csv").string()
              << " and summary.csv\n";
  }
  return 0;
}

int run(SweepCommand c) {
  const std::vector<SweepRun> runs = plan_sweep(c.spec);
  std::vector<const SweepRun*> pending;
  for (const SweepRun& run : runs) {
    if (!run_complete(run)) pending.push_back(&run);
  }
  if (c.gather_only || pending.empty()) return report_and_gather(c, runs);
  // More jobs than runs would only start idle job slots (GNU parallel starts them all: 1900 processes for
  // --jobs=100000), so the runs to do cap them.
  if (c.engine == "parallel" && static_cast<std::size_t>(c.jobs) > pending.size()) {
    if (c.jobs_given && !c.quiet) {
      std::cerr << "uavsim sweep: --jobs=" << c.jobs << " capped at " << pending.size() << ", the runs to do\n";
    }
    c.jobs = static_cast<int>(pending.size());
  }

  write_sweep_json(c.spec, runs);
  std::string jobs;
  for (const SweepRun* run : pending) {
    prepare_run(*run);
    jobs += job_line(*run) + "\n";
  }
  write_file_atomically(c.spec.output_dir / "jobs.txt", jobs);
  if (!c.quiet) {
    std::cerr << "uavsim sweep: " << runs.size() << " runs, " << runs.size() - pending.size() << " complete; "
              << (c.engine == "parallel" ? "running " : "") << pending.size()
              << (c.engine == "parallel" ? " through GNU parallel, " + std::to_string(c.jobs) + " at a time"
                                         : " into a Slurm job array")
              << "\n";
  }

  std::optional<ProgressBar> bar;
  if (progress_wanted(c.quiet)) bar.emplace(std::cerr, "sweep", static_cast<long>(pending.size()), ProgressBar::Style{});
  const PollCallback poll = [&] {
    if (bar) bar->update(finished_count(pending));
  };

  if (c.engine == "parallel") {
    fs::remove(c.spec.output_dir / "joblog.txt");
    run_gnu_parallel(c.spec.output_dir / "jobs.txt", c.spec.output_dir / "joblog.txt", c.jobs, poll);
  } else {
    const fs::path script = c.spec.output_dir / "slurm.sh";
    fs::create_directories(c.spec.output_dir / "slurm");
    write_file_atomically(script, slurm_script(c.spec, pending, c.sbatch_options));
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
    if (!c.submit) {
      bar.reset();
      std::cout << "wrote " << script.string() << ": " << pending.size() << " runs as a Slurm job array.\n"
                << "Submit it with: sbatch " << script.string() << "\n"
                << "Once it has finished, gather with this command and --gather-only.\n";
      return 0;
    }
    const std::string job_id = slurm_submit(script);
    if (!c.quiet) std::cerr << "uavsim sweep: submitted Slurm job " << job_id << "; waiting for it\n";
    slurm_wait(job_id, 0.5, poll);
  }
  if (bar) {
    bar->update(finished_count(pending));
    bar->finish();
  }
  return report_and_gather(c, runs);
}

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  SweepCommand command;
  try {
    for (const std::string& a : args) {
      if (a == "--help") {
        std::cout << kSweepUsage << sweep_options();
        return 0;
      }
    }
    command = parse(args);
    return run(command);
  } catch (const InputError& e) {
    std::cerr << "uavsim sweep: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavsim sweep: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace uavsim
