#pragma once
// A scenario: everything one run of uavsim needs, as plain data. The defaults here are the only ones:
// they are the paper's (Table I, Sec. IV-A) where the paper gives a value, and documented where it does
// not. scenario_reader.hpp fills a Scenario from an INI file and the command line.

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "uavsim/model/battery.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/model/propulsion.hpp"
#include "uavsim/model/revenue.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/run/training_engine.hpp"

namespace uavsim {

/// A node line of the scenario: where it stands and its service priority.
struct NodeSpec {
  Position position_m{0.0, 0.0};  ///< x, y in metres
  int priority = 1;  ///< 1 low .. 4 very high
};

/// Everything a run needs; every default is the paper's (Table I, Sec. IV-A) or documented.
struct Scenario {
  std::string name = "unnamed";  ///< copied into the outputs
  std::vector<std::string> policies{"greedy", "double-q"};  ///< run in this order, each from the same start
  std::uint64_t seed = 1;  ///< each policy's generator is seeded from it and the policy's name
  std::string platform_file;  ///< SimGrid XML platform; empty: built in code from [radio]

  /// [uav]: the UAV's start, speed and propulsion.
  struct Uav {
    Position start_m{0.0, 0.0};  ///< start and base: the grid's bottom-left corner
    double speed_mps = 5.0;      ///< V, Table I
    RotaryWingParams rotor;      ///< P(V), Table I
    /// The longest hover over a node for its upload before the UAV gives up (a failed step). Not in the
    /// paper (its service time is negligible): twice the time to upload a TelosB-class mote's whole 1 MB
    /// flash at 250 kbit/s (32 s), so that it never cuts a real upload short.
    double hover_timeout_s = 60.0;
  } uav;  ///< [uav]

  std::vector<NodeSpec> nodes;  ///< node-1 .. node-n in file order

  /// [nodes]: what every node holds, apart from its position and priority.
  struct Nodes {
    double data_bytes = 0.0;  ///< buffered data per node at the start of an episode (0: the paper's negligible service)
    NodeEnergyParams energy;  ///< every node's battery
  } node_settings;  ///< [nodes] data_bytes, battery_j, idle_power_w, tx_power_w

  /// [radio]: each node's dedicated link when the platform is built in code.
  struct Radio {
    double rate_bps = 250000.0;  ///< IEEE 802.15.4 at 2.4 GHz: 250 kbit/s
    double latency_s = 0.0;      ///< per upload; 0 keeps the paper's negligible service time
  } radio;  ///< [radio]

  RevenueWeights revenue;  ///< [revenue] w1, w2, w3 (eq. 5)

  FaultPlan faults;  ///< [faults]: injected outages, in episode time; none by default

  /// [training]: the schedule and the learning parameters.
  struct Training {
    TrainingSchedule schedule;  ///< 8000 episodes, epsilon 1 until 1000, 0 at 6400
    LearningParams learning;    ///< alpha 0.5, gamma 0.95
    TrainingEngine engine = TrainingEngine::simulation;  ///< where learners train (model: no SimGrid)
  } training;  ///< [training]

  /// Each registered policy's own section, by section name ("double_q"), defaults filled in.
  std::map<std::string, PolicyOptions> policy_options;
};

/// The decision problem of a scenario, with node i's service time `service_time_s[i]`.
DecisionProblem::Config problem_config(const Scenario& scenario, std::span<const double> service_time_s);

/// Every node's service time when it uploads [nodes] data_bytes over the [radio] link.
std::vector<double> radio_service_times_s(const Scenario& scenario);

}  // namespace uavsim
