#include "study/sweep.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "text.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/content_hash.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/version.hpp"

namespace uavsim {

namespace fs = std::filesystem;

namespace {

/// The files of a complete run: uavsim writes them last, atomically, and only if the run succeeded.
const char* const kOutputs[] = {"summary.json", "episodes.csv", "trajectory.csv"};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!text.empty() && text.back() == separator) parts.emplace_back();
  return parts;
}

std::uint64_t parse_seed(const std::string& text, const std::string& list) {
  std::uint64_t value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw InputError("--seeds=" + list + ": '" + text + "' is not a seed (a non-negative integer)");
  }
  return value;
}

/// Checks "key=value" and returns the key.
std::string override_key(const std::string& text, const std::string& where) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) throw InputError(where + ": '" + text + "' is not key=value");
  return text.substr(0, equals);
}

/// Directory names keep letters, digits and . _ + - = , and turn anything else into '_'.
std::string path_safe(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      std::string_view("._+-=,").find(c) != std::string_view::npos;
    out += keep ? c : '_';
  }
  return out;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Checks a run as the run checks itself before it starts, and returns the seed it uses: its command line
/// and scenario, and with `build`, its decision problem, each of its policies built with its options, and
/// its --policy-in file loaded into them. A platform file's routes need SimGrid, which the sweep does not
/// start: with one, the problem is built without the service times, which the run checks with the
/// platform itself.
std::uint64_t check_run(const std::vector<std::string>& args, bool build) {
  const Invocation invocation = parse_command_line(args);
  const Scenario& scenario = invocation.scenario;
  if (!build) return scenario.seed;
  try {
    const DecisionProblem problem(scenario.platform_file.empty() ? problem_config(scenario)
                                                                  : problem_config(scenario, {}));
    Recorder recorder;
    const RunSettings settings = run_settings(scenario);
    std::vector<PolicyRun> runs = make_policy_runs(settings, problem, recorder);
    const RunOptions& options = invocation.options;
    if (!options.policy_in.empty()) {
      load_policies(options.policy_in, scenario, runs,
                    options.policy_in_transfer ? PolicyLoadCheck::transfer : PolicyLoadCheck::strict);
    }
  } catch (const SettingError& e) {
    throw InputError(invocation.sources.describe(e));  // where the key was set: the file and line, or the command line
  }
  return scenario.seed;
}

}  // namespace

std::vector<std::uint64_t> parse_seed_list(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const std::string& item : split(text, ',')) {
    const auto dash = item.find('-');
    std::uint64_t first = 0;
    std::uint64_t last = 0;
    if (dash == std::string::npos) {
      first = last = parse_seed(item, text);
    } else {
      first = parse_seed(item.substr(0, dash), text);
      last = parse_seed(item.substr(dash + 1), text);
      if (last < first) throw InputError("--seeds=" + text + ": range '" + item + "' runs backwards");
      if (last - first >= 1000000) throw InputError("--seeds=" + text + ": range '" + item + "' holds over a million seeds");
    }
    for (std::uint64_t s = first;; ++s) {
      if (!seen.insert(s).second) throw InputError("--seeds=" + text + ": seed " + std::to_string(s) + " is given twice");
      seeds.push_back(s);
      if (s == last) break;
    }
  }
  if (seeds.empty()) throw InputError("--seeds=" + text + ": names no seed");
  return seeds;
}

SweepDimension parse_dimension(const std::string& text) {
  SweepDimension dimension;
  dimension.key = override_key(text, "--vary");
  dimension.values = split(text.substr(dimension.key.size() + 1), ',');
  std::set<std::string> seen;
  for (const std::string& value : dimension.values) {
    if (value.empty()) throw InputError("--vary " + text + ": an empty value");
    if (!seen.insert(value).second) throw InputError("--vary " + text + ": value '" + value + "' is given twice");
  }
  if (dimension.values.empty()) throw InputError("--vary " + text + ": no values");
  return dimension;
}

SweepCase parse_case(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || colon == 0) {
    throw InputError("--case " + text + ": expected NAME:key=value[,key=value...]");
  }
  SweepCase c;
  c.name = text.substr(0, colon);
  const std::string overrides = text.substr(colon + 1);
  if (!overrides.empty()) {
    for (const std::string& item : split(overrides, ',')) {
      override_key(item, "--case " + text);
      c.overrides.push_back(item);
    }
  }
  return c;
}

std::vector<SweepRun> plan_sweep(const SweepSpec& spec) {
  // A key may be set in one place only: on every run, by a case, by --vary, or (the seed) by --seeds.
  std::map<std::string, std::string> owner;
  auto claim = [&owner](const std::string& key, const std::string& by) {
    auto [it, fresh] = owner.emplace(key, by);
    if (!fresh && it->second != by) throw InputError(key + " is set both by " + it->second + " and by " + by);
  };
  for (const std::string& arg : spec.run_args) {
    if (arg.rfind("--", 0) != 0) throw InputError("'" + arg + "': options for the runs take the form --key=value");
    const std::string body = arg.substr(2);
    const std::string key = body.substr(0, body.find('='));
    if (key == "output" || key == "quiet" || key == "help" || key == "version") {
      throw InputError("--" + key + " is the sweep's own option, not one to pass to the runs");
    }
    if (key == "policy" && body == "policy=help") throw InputError("--policy=help lists policies; it runs nothing");
    if (key != "cfg" && key != "log") claim(key, "--" + key);
  }
  if (!spec.seeds.empty()) claim("seed", "--seeds");
  for (const SweepCase& c : spec.cases) {
    for (const std::string& o : c.overrides) claim(o.substr(0, o.find('=')), "the cases");
  }
  for (const SweepDimension& d : spec.vary) claim(d.key, "--vary " + d.key);

  std::set<std::string> case_names;
  for (const SweepCase& c : spec.cases) {
    if (!case_names.insert(c.name).second) throw InputError("--case " + c.name + ": the name is given twice");
  }

  const std::vector<std::string> scenarios = spec.scenarios.empty() ? std::vector<std::string>{""} : spec.scenarios;
  const std::vector<SweepCase> cases = spec.cases.empty() ? std::vector<SweepCase>{SweepCase{}} : spec.cases;
  const std::vector<std::optional<std::uint64_t>> seeds = [&] {
    std::vector<std::optional<std::uint64_t>> s;
    for (std::uint64_t seed : spec.seeds) s.emplace_back(seed);
    if (s.empty()) s.emplace_back();
    return s;
  }();
  std::map<std::string, std::string> hashes;  // scenario -> content hash
  for (const std::string& scenario : scenarios) {
    // The scenario's content, so that an edited scenario file redoes its runs.
    hashes[scenario] = fnv1a64_hex(scenario.empty() ? std::string(default_scenario_text()) : read_text(scenario));
  }

  // The cartesian product, the last dimension fastest: scenarios, cases, each --vary, seeds.
  std::vector<std::size_t> sizes{scenarios.size(), cases.size()};
  for (const SweepDimension& d : spec.vary) sizes.push_back(d.values.size());
  std::size_t combinations = 1;
  for (std::size_t s : sizes) combinations *= s;
  if (combinations * seeds.size() > 1000000) throw InputError("the sweep has over a million runs");

  std::vector<SweepRun> runs;
  std::map<std::string, std::string> labels;  // directory -> the combination that has it
  for (std::size_t index = 0; index < combinations; ++index) {
    std::vector<std::size_t> at(sizes.size());
    for (std::size_t rest = index, d = sizes.size(); d-- > 0;) {
      at[d] = rest % sizes[d];
      rest /= sizes[d];
    }
    SweepRun base;
    base.scenario = scenarios[at[0]];
    base.case_name = cases[at[1]].name;
    std::vector<std::string> parts;
    if (scenarios.size() > 1) parts.push_back(fs::path(base.scenario).stem().string());
    if (!base.case_name.empty()) parts.push_back(base.case_name);
    std::vector<std::string> overrides = cases[at[1]].overrides;
    for (std::size_t d = 0; d < spec.vary.size(); ++d) {
      const std::string& value = spec.vary[d].values[at[d + 2]];
      base.values.push_back(value);
      parts.push_back(spec.vary[d].key + "=" + value);
      overrides.push_back(spec.vary[d].key + "=" + value);
    }
    std::string label;
    for (const std::string& p : parts) label += (label.empty() ? "" : ",") + p;
    base.combination = path_safe(label.empty() ? "base" : label);
    auto [it, fresh] = labels.emplace(base.combination, label);
    if (!fresh) {
      throw InputError("combinations '" + it->second + "' and '" + label + "' would share the directory runs/" +
                       base.combination + ": rename a case or a scenario file");
    }

    for (const auto& seed : seeds) {
      SweepRun run = base;
      run.seed = seed;
      if (!run.scenario.empty()) run.args.push_back(fs::absolute(run.scenario).lexically_normal().string());
      run.args.insert(run.args.end(), spec.run_args.begin(), spec.run_args.end());
      for (const std::string& o : overrides) run.args.push_back("--" + o);
      if (seed) run.args.push_back("--seed=" + std::to_string(*seed));

      // Checked as uavsim would check it, so a bad value stops the sweep before anything runs. The runs of a
      // combination differ only in their seed, which builds nothing: the problem and the policies are built
      // once per combination, with its first seed.
      std::uint64_t effective_seed = 0;
      try {
        // --plugin is the command's, read before its parser (the sweep has loaded the plugins).
        std::vector<std::string> checked;
        for (const std::string& a : run.args) {
          if (a.rfind("--plugin=", 0) != 0) checked.push_back(a);
        }
        effective_seed = check_run(checked, &seed == &seeds.front());
      } catch (const InputError& e) {
        throw InputError("run " + run.combination + (seed ? " seed " + std::to_string(*seed) : "") + ": " + e.what());
      }
      run.effective_seed = effective_seed;
      run.dir = (fs::absolute(spec.output_dir) / "runs" / run.combination / ("seed-" + std::to_string(effective_seed)))
                    .lexically_normal();
      run.args.push_back("--quiet");
      run.args.push_back("--output=" + run.dir.string());
      std::vector<std::string> words{spec.uavsim.string()};
      words.insert(words.end(), run.args.begin(), run.args.end());
      run.command = study_text::shell_command(words);
      run.spec = run.command + "\nscenario_fnv1a64 " + hashes[run.scenario] + "\nuavsim " + kVersion + "\n";
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

bool run_complete(const SweepRun& run) {
  for (const char* output : kOutputs) {
    std::error_code ec;
    if (!fs::is_regular_file(run.dir / output, ec)) return false;
  }
  if (read_text(run.dir / "command.txt") != run.spec) return false;
  // A run stopped by SIGINT or SIGTERM writes its outputs too, and says so (docs/reliability.md).
  const nlohmann::json summary = nlohmann::json::parse(read_text(run.dir / "summary.json"), nullptr, false);
  if (!summary.is_object() || summary.value("interrupted", false)) return false;
  // A rounds-mode run also writes rounds.csv (before summary.json).
  std::error_code ec;
  return summary.value("mission", "episodes") != "rounds" || fs::is_regular_file(run.dir / "rounds.csv", ec);
}

void prepare_run(const SweepRun& run) {
  fs::create_directories(run.dir);
  for (const char* stale : {"summary.json", "episodes.csv", "trajectory.csv", "uploads.csv", "rounds.csv", "log.txt",
                            "exit_status"}) {
    fs::remove(run.dir / stale);
  }
  write_file_atomically(run.dir / "command.txt", run.spec);
}

std::string job_line(const SweepRun& run) {
  using study_text::shell_word;
  return run.command + " >" + shell_word((run.dir / "log.txt").string()) + " 2>&1; s=$?; echo $s >" +
         shell_word((run.dir / "exit_status").string()) + "; exit $s";
}

void write_sweep_json(const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  nlohmann::json cases = nlohmann::json::array();
  for (const SweepCase& c : spec.cases) cases.push_back({{"name", c.name}, {"overrides", c.overrides}});
  nlohmann::json vary = nlohmann::json::array();
  for (const SweepDimension& d : spec.vary) vary.push_back({{"key", d.key}, {"values", d.values}});
  nlohmann::json list = nlohmann::json::array();
  const fs::path root = fs::absolute(spec.output_dir).lexically_normal();
  for (const SweepRun& run : runs) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t d = 0; d < spec.vary.size(); ++d) values[spec.vary[d].key] = run.values[d];
    list.push_back({{"combination", run.combination},
                    {"scenario", run.scenario},
                    {"case", run.case_name},
                    {"values", values},
                    {"seed", run.effective_seed},
                    {"dir", run.dir.lexically_relative(root).string()},
                    {"command", run.command}});
  }
  const nlohmann::json sweep = {{"scenarios", spec.scenarios}, {"cases", cases},   {"vary", vary},
                                {"seeds", spec.seeds},         {"run_args", spec.run_args},
                                {"uavsim", spec.uavsim.string()}, {"runs", list}};
  fs::create_directories(spec.output_dir);
  write_file_atomically(spec.output_dir / "sweep.json", sweep.dump(2) + "\n");
}

std::string slurm_script(const SweepSpec& spec, const std::vector<const SweepRun*>& runs,
                         const std::vector<std::string>& sbatch_options) {
  const fs::path root = fs::absolute(spec.output_dir).lexically_normal();
  std::ostringstream out;
  out << "#!/bin/bash\n"
      << "# Written by uavsim sweep: " << runs.size() << " runs of the sweep in " << root.string()
      << ", one task of a Slurm job array each.\n"
      << "# Submit:  sbatch " << (root / "slurm.sh").string() << "\n"
      << "# Then, once the array has finished, gather with the same uavsim sweep command and --gather-only.\n"
      << "#SBATCH --job-name=uavsim-sweep\n"
      << "#SBATCH --array=1-" << runs.size() << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=1\n"
      << "#SBATCH --output=" << (root / "slurm" / "%A_%a.out").string() << "\n"
      // Relative paths among the options passed to the runs mean what they meant to the sweep.
      << "#SBATCH --chdir=" << fs::current_path().string() << "\n";
  for (const std::string& option : sbatch_options) out << "#SBATCH " << option << "\n";
  out << "\ncase \"${SLURM_ARRAY_TASK_ID:?not a Slurm array task}\" in\n";
  for (std::size_t i = 0; i < runs.size(); ++i) out << "  " << i + 1 << ") " << job_line(*runs[i]) << " ;;\n";
  out << "  *) echo \"uavsim sweep: no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 1 ;;\nesac\n";
  return out.str();
}

std::string failure_report(const SweepRun& run) {
  std::string status = read_text(run.dir / "exit_status");
  while (!status.empty() && (status.back() == '\n' || status.back() == ' ')) status.pop_back();
  std::string report = "run " + run.combination + " seed " + std::to_string(run.effective_seed);
  if (status.empty()) {
    report += " did not finish (no exit status: killed, or never started)";
  } else if (status == "0") {
    report += " exited 0 but its outputs are missing";
  } else {
    report += " failed with exit status " + status;
  }
  report += "\n  command: " + run.command;
  // The end of its log: uavsim's error is its last line.
  std::vector<std::string> lines;
  std::istringstream log(read_text(run.dir / "log.txt"));
  for (std::string line; std::getline(log, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  const std::size_t first = lines.size() > 5 ? lines.size() - 5 : 0;
  if (lines.empty()) report += "\n  (log.txt is empty or missing)";
  for (std::size_t i = first; i < lines.size(); ++i) report += "\n  | " + lines[i];
  return report;
}

}  // namespace uavsim
