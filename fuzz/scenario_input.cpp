#include "scenario_input.hpp"

#include <algorithm>
#include <exception>
#include <sstream>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"

namespace uavsim::fuzz {

namespace {

constexpr const char* kSource = "fuzz.ini";
constexpr std::size_t kMaxNodesToRun = 4;  // policies and episodes only for small problems (tables grow as 5^n)

struct Input {
  std::vector<std::string> args;
  std::string text;
};

Input split(std::string_view input) {
  Input out;
  const std::string_view marker = "%%\n";
  std::size_t at = input.rfind(marker, 0) == 0 ? 0 : input.find("\n%%\n");
  if (at == std::string_view::npos) {
    out.text = input;
    return out;
  }
  const std::string_view head = input.substr(0, at);
  out.text = input.substr(at == 0 ? marker.size() : at + 1 + marker.size());
  std::size_t begin = 0;
  while (begin < head.size()) {
    std::size_t end = head.find('\n', begin);
    if (end == std::string_view::npos) end = head.size();
    out.args.emplace_back(head.substr(begin, end - begin));
    begin = end + 1;
  }
  return out;
}

bool starts_with(const std::string& s, std::string_view prefix) { return s.rfind(prefix, 0) == 0; }

std::string check_message(const std::string& message, std::initializer_list<std::string_view> sources,
                          const char* stage) {
  const std::string problem = check_error_message(message, sources);
  return problem.empty() ? problem : std::string(stage) + ": " + problem;
}

/// What follows a successful read: the decision problem, the policies and two episodes of each.
std::string use(const Scenario& scenario, const SettingSources& sources, std::string_view file) {
  try {
    const DecisionProblem problem(problem_config(scenario));
    if (scenario.nodes.size() > kMaxNodesToRun) return "";
    Scenario small = scenario;
    small.training.schedule.episodes = std::min(small.training.schedule.episodes, 2);
    Recorder recorder;
    const RunSettings settings = run_settings(small);
    std::vector<PolicyRun> runs = make_policy_runs(settings, problem, recorder);
    ModelWorld world(problem, &small.faults);
    run_policies(settings, problem, runs, world);
  } catch (const SettingError& e) {
    return check_message(sources.describe(e), {file, "command line"}, "after reading");
  } catch (const InputError& e) {
    return std::string("after reading: an InputError that names no setting: ") + e.what();
  }
  return "";
}

}  // namespace

std::string check_error_message(const std::string& message, std::initializer_list<std::string_view> sources) {
  if (message.empty()) return "empty error message";
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return "a control character in the message (one line, printable): " + one_line(message);
  }
  for (std::string_view source : sources) {
    if (starts_with(message, source)) return "";
  }
  return "the error does not say where: " + message;
}

std::string check_scenario_input(std::string_view input) {
  const Input in = split(input);
  std::string problem;
  try {
    // The file with overrides, as read_scenario() takes them: key=value without the dashes.
    std::vector<std::string> overrides;
    for (const std::string& arg : in.args) overrides.push_back(starts_with(arg, "--") ? arg.substr(2) : arg);
    std::istringstream text(in.text);
    SettingSources sources;
    bool read = false;
    Scenario scenario;
    try {
      scenario = read_scenario(text, kSource, overrides, &sources);
      read = true;
    } catch (const InputError& e) {
      problem = check_message(e.what(), {kSource, "command line"}, "read_scenario");
    }
    if (read) problem = use(scenario, sources, kSource);
    if (!problem.empty()) return problem;

    // The same arguments as a command line over the embedded scenario; none that opens a file.
    std::vector<std::string> args;
    for (const std::string& arg : in.args) {
      if (starts_with(arg, "--") && !starts_with(arg, "--scenario")) args.push_back(arg);
    }
    try {
      const Invocation invocation = parse_command_line(args);
      const RunOptions& o = invocation.options;
      if (!o.help && !o.version && !o.list_policies) problem = use(invocation.scenario, invocation.sources, "embedded");
    } catch (const SettingError& e) {
      problem = "parse_command_line: a SettingError escaped: " + std::string(e.what());
    } catch (const InputError& e) {
      // Boost reads "--=x" and "-- x" as the scenario file x: the error names it.
      problem = check_message(e.what(), {"command line", "embedded", "cannot read scenario file '"}, "parse_command_line");
    }
  } catch (const std::exception& e) {
    return std::string("an exception other than InputError: ") + e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
  return problem;
}

}  // namespace uavsim::fuzz
