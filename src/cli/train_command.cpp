// uavsim train: trains a ddqn model on generated layouts (train/ddqn_trainer.hpp) and writes its file.
//
//   uavsim train --nodes=MIN-MAX [SCENARIO.ini] [--cells=auto|C] [--cell-size-m=M] [--placement=mixed|cells|uniform]
//                [--priorities=LOW-HIGH] [--same-priority-share=F] [--data-bytes=LOW-HIGH] [--key=value ...]
//                [--seed=S] [--init-model=FILE] [--time-limit-s=T] --model-out=FILE [--output=DIR] [--quiet]
//
// Every layout is drawn as `uavsim generate` draws one, over the base scenario (SCENARIO.ini, or the
// embedded paper scenario 1) with its keys and the command line's (--revenue.w1=300, --uav.speed_mps=8,
// the [ddqn] learning keys such as --ddqn.steps=50000): only the nodes change.

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "study/generator.hpp"
#include "uavsim/common/atomic_file.hpp"
#include "uavsim/common/content_hash.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/output/training_outputs.hpp"
#include "uavsim/policy/ddqn/ddqn_policy.hpp"
#include "uavsim/run/monitor_chain.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/train/ddqn_trainer.hpp"

namespace uavsim {

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace {

// The usage text as it prints, in a raw literal.
constexpr const char* kTrainUsage = R"usage(usage: uavsim train --nodes=MIN-MAX [SCENARIO.ini] [--cells=auto|C] [--cell-size-m=M]
                    [--placement=mixed|cells|uniform] [--priorities=LOW-HIGH] [--same-priority-share=F]
                    [--data-bytes=LOW-HIGH] [--key=value ...] [--seed=S] [--init-model=FILE]
                    [--time-limit-s=T] --model-out=FILE [--output=DIR] [--quiet]

Trains a ddqn (Deep Double Q-learning over a set Q-network) in the engine-free model on layouts drawn
afresh for each episode: MIN..MAX nodes (log-uniformly), on the cell centres or anywhere in a square field
of the paper's density (--cells=auto: ceil(sqrt(6 n)) cells of 50 m a side), priorities LOW..HIGH (on a
share F of the layouts one priority for all nodes, as in the rounds mode after equal drain), each node's
data drawn from --data-bytes (the rounds mode's unequal uploads), the UAV at (0, 0), every other setting
from SCENARIO.ini (default: the paper's scenario 1) and the --key=value scenario keys, the [ddqn]
learning keys among them (uavsim --help lists them). Writes the model with the
lowest gap to ils on its validation layouts to FILE (with --ddqn.keep=last, the network at the end of
training); with --output, also training.csv (the learning curve), validation.csv, summary.json, and at
each validation checkpoints/best.json, last.json and step-NNNNNNN.json (the network at that step). The
same arguments and seed give the same model, unless --time-limit-s cuts training short. --init-model=FILE
starts from FILE's network (and its shape) instead of a random one, to fine-tune it.

)usage";

po::options_description train_options() {
  po::options_description o("Training options");
  o.add_options()("nodes", po::value<std::string>(), "MIN-MAX or N: nodes of the layouts (required)")(
      "cells", po::value<std::string>(), "auto or C: cells a side of the square grid [auto: ceil(sqrt(6 n))]")(
      "cell-size-m", po::value<std::string>(), "M: cell side in metres [50]")(
      "placement", po::value<std::string>(), "mixed, cells or uniform: where nodes go [mixed: half each]")(
      "priorities", po::value<std::string>(), "LOW-HIGH or P: the priorities drawn [1-4]")(
      "same-priority-share", po::value<std::string>(),
      "F: the share of layouts whose nodes all have one priority, drawn from LOW..HIGH [0]")(
      "data-bytes", po::value<std::string>(), "LOW-HIGH: each node's data drawn uniformly [nodes.data_bytes]")(
      "seed", po::value<std::string>(), "S: seed of the networks, layouts and exploration [1]")(
      "init-model", po::value<std::string>(), "FILE: start from this model's network (fine-tune it) [random]")(
      "time-limit-s", po::value<std::string>(), "T: stop training after T s of wall-clock time [none]")(
      "model-out", po::value<std::string>(), "FILE: where to write the model (required)")(
      "output", po::value<std::string>(), "DIR: the learning curve, validation, summary and checkpoints")(
      "scenario", po::value<std::string>(), "the base scenario file (also the first positional argument)")(
      "quiet", "no progress bar")("help", "this help");
  return o;
}

template <class Number>
Number number(const std::string& option, const std::string& text) {
  Number value{};
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw InputError("--" + option + "=" + text + ": not a number");
  }
  return value;
}

std::pair<int, int> range(const std::string& option, const std::string& text) {
  const auto dash = text.find('-');
  try {
    const int low = number<int>(option, text.substr(0, dash));
    const int high = dash == std::string::npos ? low : number<int>(option, text.substr(dash + 1));
    return {low, high};
  } catch (const InputError&) {  // named whole: "--nodes=-1", not the empty text before its dash
    throw InputError("--" + option + "=" + text + ": must be MIN-MAX or N, whole numbers");
  }
}

/// The keys of the base scenario that uavsim train cannot honour: it trains one UAV on single missions
/// without faults in the engine-free model, so a fleet, an outage or the rounds mode would be ignored.
void refuse_untrainable(const Scenario& base) {
  if (base.fleet.uavs > 1) {
    throw SettingError("fleet.uavs", std::to_string(base.fleet.uavs), "uavsim train trains one UAV");
  }
  if (!base.faults.empty()) {
    const Fault& f = base.faults.faults().front();
    throw SettingError(std::string("faults.") + fault_key(f.kind), std::to_string(f.node + 1),
                       "uavsim train trains without faults");
  }
  if (base.mission.mode == Scenario::Mission::Mode::rounds) {
    throw SettingError("mission.mode", "rounds", "uavsim train trains on single missions (mission.mode = episodes)");
  }
}

/// --init-model=PATH: the training starts from PATH's network (fine-tuning it) instead of a random one. The
/// network's shape is the model's; a [ddqn] network key set, in the file or on the command line, to another
/// value is refused, naming it.
void start_from_model(const std::string& path, const SettingSources& sources, DdqnTrainingPlan& plan) {
  const std::string text = read_ddqn_model_text(path, "--init-model=" + path);
  const DdqnModel model = parse_ddqn_model(text, "--init-model=" + path);
  const nn::SetQConfig& saved = model.network;
  const nn::SetQConfig& given = plan.learning.network;
  const std::tuple<const char*, std::string, std::string> shape[] = {
      {"ddqn.architecture", std::string(nn::to_string(given.architecture)),
       std::string(nn::to_string(saved.architecture))},
      {"ddqn.encoder_width", std::to_string(given.encoder_width), std::to_string(saved.encoder_width)},
      {"ddqn.context_width", std::to_string(given.context_width), std::to_string(saved.context_width)},
      {"ddqn.scorer_width", std::to_string(given.scorer_width), std::to_string(saved.scorer_width)}};
  for (const auto& [key, value, model_value] : shape) {
    if (sources.was_set(key) && value != model_value) {
      throw SettingError(key, value,
                         "--init-model=" + path + " has " + model_value + " (leave the key out, or set it to that)");
    }
  }
  plan.learning.network = saved;
  plan.initial_parameters = model.parameters;
  plan.training_notes["init_model"] = path;
  plan.training_notes["init_model_fnv1a64"] = fnv1a64_hex(text);
}

/// What a training writes into --output while it runs (training.csv, the checkpoints) and the directories it
/// creates for them: all of it is removed again if the training fails (a full disk, a loss that is not
/// finite), so that a train leaves its whole output set or none of it.
class WrittenDuringTraining {
 public:
  WrittenDuringTraining() = default;
  WrittenDuringTraining(const WrittenDuringTraining&) = delete;
  WrittenDuringTraining& operator=(const WrittenDuringTraining&) = delete;
  ~WrittenDuringTraining() {
    if (kept_) return;
    std::error_code ec;
    for (const fs::path& file : files_) fs::remove(file, ec);
    for (auto dir = directories_.rbegin(); dir != directories_.rend(); ++dir) fs::remove(*dir, ec);  // if empty
  }

  /// Creates `dir` and its missing parents, remembering those it created.
  void create_directories(const fs::path& dir) {
    std::vector<fs::path> missing;
    for (fs::path d = fs::absolute(dir); !fs::exists(d); d = d.parent_path()) missing.push_back(d);
    for (auto d = missing.rbegin(); d != missing.rend(); ++d) {
      fs::create_directory(*d);
      directories_.push_back(*d);
    }
  }
  /// write_file_atomically, remembering the file.
  void write(const fs::path& path, std::string_view content) {
    if (std::find(files_.begin(), files_.end(), path) == files_.end()) files_.push_back(path);
    write_file_atomically(path, content);
  }
  /// The training succeeded: its files stay.
  void keep() { kept_ = true; }

 private:
  std::vector<fs::path> files_;
  std::vector<fs::path> directories_;
  bool kept_ = false;
};

/// --model-out and --output, checked before training, which may take hours: the model's directory must
/// exist (it is not created), and --output must be able to take every file of the set.
void check_train_outputs(const std::string& model_out, const std::string& output) {
  if (model_out.empty()) throw InputError("--model-out needs a file name");
  check_output_file(model_out, "--model-out=" + model_out);
  if (output.empty()) return;
  check_output_dir(output, "--output=" + output,
                   {"training.csv", "validation.csv", "summary.json", "checkpoints/best.json", "checkpoints/last.json"});
  if (fs::exists(fs::path(output) / "checkpoints") && !fs::is_directory(fs::path(output) / "checkpoints")) {
    throw InputError("--output=" + output + ": " + (fs::path(output) / "checkpoints").string() +
                     " exists and is not a directory");
  }
}

/// The base scenario (the positional file, or the embedded paper scenario 1) with the command line's
/// scenario keys.
Scenario read_base_scenario(const SubcommandLine& line, SettingSources& sources) {
  std::vector<std::string> overrides;
  for (const std::string& arg : line.pass_through) overrides.push_back(arg.substr(2));
  if (line.options.count("scenario")) {
    const std::string path = line.options["scenario"].as<std::string>();
    std::ifstream file(path);
    if (!file) throw InputError(path + ": cannot read scenario file");
    return read_scenario(file, path, overrides, &sources);
  }
  std::istringstream text(default_scenario_text());
  return read_scenario(text, "the embedded paper scenario 1", overrides, &sources);
}

/// --placement: mixed (default), cells or uniform.
Placement placement_option(const po::variables_map& vm) {
  const std::string placement = vm.count("placement") ? vm["placement"].as<std::string>() : "mixed";
  if (placement == "mixed") return Placement::mixed;
  if (placement == "cells") return Placement::cells;
  if (placement == "uniform") return Placement::uniform;
  throw InputError("--placement=" + placement + ": must be mixed, cells or uniform");
}

/// The layouts' generator, from the layout options (--cells, --cell-size-m, --priorities, --data-bytes,
/// --same-priority-share): a layout of n nodes from a seed, on the cells or anywhere, over `base`. The
/// rounds mode's options are noted in the plan's training notes when given (their defaults, a share of 0
/// and the scenario's data, are not, so that the models trained before them read the same).
void set_layouts(const po::variables_map& vm, const Scenario& base, DdqnTrainingPlan& plan) {
  GeneratorSpec spec;
  const std::string cells = vm.count("cells") ? vm["cells"].as<std::string>() : "auto";
  const int fixed_cells = cells == "auto" ? 0 : number<int>("cells", cells);
  if (vm.count("cell-size-m")) spec.cell_size_m = number<double>("cell-size-m", vm["cell-size-m"].as<std::string>());
  for (const char* option : {"same-priority-share", "data-bytes"}) {
    std::string key = option;
    std::replace(key.begin(), key.end(), '-', '_');  // the model file's keys are snake_case
    if (vm.count(option)) plan.training_notes[key] = vm[option].as<std::string>();
  }
  if (vm.count("priorities")) set_priorities(spec, vm["priorities"].as<std::string>());
  if (vm.count("data-bytes")) set_data_bytes(spec, vm["data-bytes"].as<std::string>());
  if (vm.count("same-priority-share")) {
    spec.same_priority_share = number<double>("same-priority-share", vm["same-priority-share"].as<std::string>());
  }
  plan.layout = [base, spec, fixed_cells](int nodes, std::uint64_t seed, bool on_cells) {
    GeneratorSpec s = spec;
    s.nodes = nodes;
    s.cells_x = s.cells_y = fixed_cells > 0 ? fixed_cells : cells_per_side_for(nodes);
    s.placement = on_cells ? Placement::cells : Placement::uniform;
    s.seed = seed;
    Scenario scenario = base;
    scenario.nodes = generate_nodes(s);
    // Each layout's episode gets a world of its own: under the random channel its draws come from the
    // layout's seed, so that episodes do not all meet the same channel (the mean channel draws nothing).
    scenario.seed = seed;
    return problem_config(scenario);
  };
  // Every layout is checked once before training: the generator's and the decision problem's errors.
  for (int n : {plan.min_nodes, plan.max_nodes}) {
    const DecisionProblem check(plan.layout(n, 1, true));
    (void)check;
  }
}

/// What uavsim train trains: the base scenario's [ddqn] keys and gamma, then its own flags.
DdqnTrainingPlan training_plan(const po::variables_map& vm, const Scenario& base, const SettingSources& sources) {
  refuse_untrainable(base);
  DdqnTrainingPlan plan;
  set_ddqn_plan(base.policy_options.at("ddqn"), base.training.learning.gamma, plan);
  std::tie(plan.min_nodes, plan.max_nodes) = range("nodes", vm["nodes"].as<std::string>());
  if (plan.min_nodes < 2 || plan.max_nodes < plan.min_nodes) {
    throw InputError("--nodes=" + vm["nodes"].as<std::string>() + ": must be MIN-MAX with 2 <= MIN <= MAX");
  }
  if (vm.count("init-model")) start_from_model(vm["init-model"].as<std::string>(), sources, plan);
  if (vm.count("seed")) plan.seed = number<std::uint64_t>("seed", vm["seed"].as<std::string>());
  if (vm.count("time-limit-s")) {
    plan.time_limit_s = number<double>("time-limit-s", vm["time-limit-s"].as<std::string>());
    if (!(plan.time_limit_s > 0.0)) throw InputError("--time-limit-s=" + vm["time-limit-s"].as<std::string>() + ": must be > 0");
  }
  plan.placement = placement_option(vm);
  set_layouts(vm, base, plan);
  return plan;
}

/// The trained model on each validation layout, beside the trainer's references (validation.csv).
std::vector<DdqnValidationRow> validation_rows(const DdqnTrainer& trainer, const DdqnModel& model, double gamma) {
  const DdqnValidation& v = trainer.validation();
  nn::SetQNetwork<float> network(model.network);
  network.set_parameters(model.parameters);
  std::vector<DdqnValidationRow> rows;
  for (std::size_t i = 0; i < v.layouts.size(); ++i) {
    const DecisionProblem& problem = v.layouts[i]->problem;
    Rng unused(0);
    DdqnPolicy policy(problem, std::make_unique<nn::SetQNetwork<float>>(network), unused, gamma);
    rows.push_back({problem.node_count(), v.reference_return[i], v.greedy_return[i],
                    greedy_episode_return(policy, problem, gamma)});
  }
  return rows;
}

}  // namespace

int train_command(const std::vector<std::string>& args) {
  SettingSources sources;
  try {
    for (const std::string& a : args) {
      if (a == "--help") {
        std::cout << kTrainUsage << train_options();
        return 0;
      }
    }
    po::positional_options_description positional;
    positional.add("scenario", 1);
    const SubcommandLine line = parse_subcommand_line(args, train_options(), positional);
    const po::variables_map& vm = line.options;
    if (!vm.count("nodes")) throw InputError("--nodes=MIN-MAX is required");
    if (!vm.count("model-out")) throw InputError("--model-out=FILE is required");
    const std::string model_out = vm["model-out"].as<std::string>();
    const std::string output = vm.count("output") ? vm["output"].as<std::string>() : std::string();
    check_train_outputs(model_out, output);
    const Scenario base = read_base_scenario(line, sources);
    const DdqnTrainingPlan plan = training_plan(vm, base, sources);

    DdqnTrainer trainer(plan);
    MonitorChain monitors;
    TrainingProgress progress(std::cerr, &ProgressBar::steady_seconds, "steps");
    if (progress_wanted(vm.count("quiet") > 0)) monitors.add(progress);
    InterruptMonitor interrupt;
    monitors.add(interrupt);

    std::string curve = ddqn_curve_header();
    const fs::path dir(output);
    WrittenDuringTraining written;  // removed again unless the training and its last files succeed
    if (!output.empty()) written.create_directories(dir / "checkpoints");
    const DdqnModel model = trainer.train(
        &monitors,
        [&](const DdqnTrainingRow& r) {
          curve += ddqn_curve_line(r);
          if (!output.empty()) written.write(dir / "training.csv", curve);
        },
        [&](long step, const DdqnModel& best, const DdqnModel& last) {
          if (output.empty()) return;
          written.write(dir / "checkpoints" / "best.json", ddqn_model_text(best));
          written.write(dir / "checkpoints" / "last.json", ddqn_model_text(last));
          // Every validation's network is kept too (80 kB each at the shipped size), so that the checkpoints
          // of one training can be evaluated and compared after it (docs/scaling.md does).
          char name[32];
          std::snprintf(name, sizeof name, "step-%07ld.json", step);
          written.write(dir / "checkpoints" / name, ddqn_model_text(last));
        });

    // The model and the files that summarize the training are one set, written after everything else.
    std::vector<OutputFile> files = {{model_out, ddqn_model_text(model)}};
    if (!output.empty()) {
      files.push_back({dir / "validation.csv", ddqn_validation_csv(validation_rows(trainer, model, plan.learning.gamma))});
      files.push_back({dir / "summary.json", ddqn_training_summary(model_out, model, InterruptMonitor::exit_status() != 0,
                                                                   trainer.stopped_early())});
    }
    write_files_atomically(files);
    written.keep();
    std::cerr << "uavsim train: " << model_out << ": " << model.parameters.size() << " parameters, "
              << model.training.at("steps_done") << " steps, validation gap to ils "
              << format_text("%.2f%%", 100.0 * std::stod(model.training.at("validation_gap"))) << " (greedy "
              << format_text("%.2f%%", 100.0 * trainer.validation().greedy_gap) << ")\n";
    return InterruptMonitor::exit_status();
  } catch (const SettingError& e) {
    std::cerr << "uavsim train: " << sources.describe(e) << "\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "uavsim train: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "uavsim train: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace uavsim
