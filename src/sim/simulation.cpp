#include "uavsim/sim/simulation.hpp"

#include <simgrid/s4u.hpp>

#include "uavsim/model/radio.hpp"
#include "uavsim/run/mission.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/sim/fault_injector.hpp"
#include "uavsim/sim/fleet.hpp"
#include "uavsim/sim/uav.hpp"

XBT_LOG_NEW_CATEGORY(uavsim, "uavsim: UAV base station simulator");

namespace sg4 = simgrid::s4u;

namespace uavsim {

// SimGrid's fast contexts switch stacks behind AddressSanitizer's back (Debian's build has no fiber
// annotations), which it reports as stack-buffer-overflows that are not there: an ASan build of uavsim
// runs its actors on threads instead (slower, but clean). The user's --cfg still wins.
#if defined(__SANITIZE_ADDRESS__)
#define UAVSIM_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UAVSIM_ASAN 1
#endif
#endif

std::vector<std::string> Simulation::default_simgrid_args() {
  std::vector<std::string> args{"--log=xbt_cfg.thres:warning", "--cfg=network/model:CM02",
                                "--cfg=network/crosstraffic:0", "--cfg=network/TCP-gamma:0"};
#ifdef UAVSIM_ASAN
  args.push_back("--cfg=contexts/factory:thread");
#endif
  return args;
}

Simulation::Simulation(const Scenario& scenario, const std::vector<std::string>& simgrid_args)
    : Simulation(scenario, simgrid_args, false) {}

Simulation::Simulation(const Scenario& scenario_in, const std::vector<std::string>& simgrid_args, bool as_fleet)
    : scenario_(scenario_in), run_settings_(run_settings(scenario_)), as_fleet_(as_fleet) {
  const Scenario& scenario = scenario_;
  std::vector<std::string> args{"uavsim"};
  for (const std::string& a : default_simgrid_args()) args.push_back(a);
  for (const std::string& a : simgrid_args) args.push_back(a);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(args.size());
  engine_ = std::make_unique<sg4::Engine>(&argc, argv.data());

  const int n = static_cast<int>(scenario.nodes.size());
  hosts_ = scenario.platform_file.empty() ? build_field_platform(scenario)
                                          : load_field_platform(*engine_, scenario.platform_file, n);
  DecisionProblem::Config config = problem_config(scenario, route_uplinks(hosts_));
  config.start_m = scenario.base_of(0);
  problem_ = std::make_unique<DecisionProblem>(config);
  // The other UAVs' problems share the first's tables of the nodes (n x n distances): held once, not K times.
  for (int k = 1; k < scenario.fleet.uavs; ++k) {
    fleet_problems_.push_back(std::make_unique<DecisionProblem>(*problem_, scenario.base_of(k)));
  }
  for (int i = 0; i < n; ++i) {
    const NodeParams params = node_params(scenario, i);
    nodes_.push_back(std::make_unique<SensorNode>(i, hosts_.nodes[i], params.energy, params.data));
  }
  make_runs();
}

void Simulation::make_runs() {
  runs_.clear();
  fleet_runs_.clear();
  runs_ = make_policy_runs(run_settings_, *problem_, recorder_);
  for (int k = 1; k < scenario_.fleet.uavs; ++k) fleet_runs_.push_back(make_fleet_policy_runs(run_settings_, problem_of(k), k));
}

Simulation::~Simulation() = default;

const Recorder& Simulation::run(TrainingMonitor* monitor) {
  // Run again, the simulation starts over as a fresh one would (only its clock goes on): new policies from
  // the same seeds, new records. Without this a second run would go on learning and add to the records.
  if (ran_) {
    runs_.clear();
    recorder_ = Recorder();
    make_runs();
  }
  ran_ = true;

  std::vector<SensorNode*> nodes;
  for (auto& node : nodes_) {
    node->start();
    nodes.push_back(node.get());
  }
  std::unique_ptr<FaultInjector> faults;
  if (!scenario_.faults.empty()) {
    faults = std::make_unique<FaultInjector>(scenario_.faults, nodes, hosts_.uav);
    faults->start();
  }
  if (scenario_.fleet.uavs > 1 || as_fleet_) {
    std::vector<const DecisionProblem*> problems;
    std::vector<std::vector<PolicyRun>*> runs{&runs_};
    for (int k = 0; k < scenario_.fleet.uavs; ++k) problems.push_back(&problem_of(k));
    for (auto& r : fleet_runs_) runs.push_back(&r);
    Fleet fleet(scenario_, problems, hosts_.uavs, nodes, hosts_.radios, faults.get(), runs, monitor);
    fleet.start();
    engine_->run();
    fleet.check_finished();
    return recorder_;
  }
  Uav uav(hosts_.uav, *problem_, nodes, faults.get());
  if (problem_->shares_medium() || problem_->config().channel.random() || problem_->collects_in_flight()) {
    uav.world().set_radio_links(hosts_.radios);
  }
  // [training] engine = model: learners train here, off the engine, meeting the same faults.
  ModelWorld model(*problem_, &scenario_.faults);
  uav.start([&](World& world) {
    World& training_world = scenario_.training.engine == TrainingEngine::model ? static_cast<World&>(model) : world;
    run_policies(run_settings_, *problem_, runs_, training_world, world, monitor);
  });
  engine_->run();
  uav.check_finished();
  return recorder_;
}

}  // namespace uavsim
