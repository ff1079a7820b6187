#pragma once
// A scenario: everything one run of uavsim needs, as plain data. The defaults here are the only ones:
// they are the paper's (Table I, Sec. IV-A) where the paper gives a value, and documented where it does
// not. scenario_reader.hpp fills a Scenario from an INI file and the command line.

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "uavsim/model/battery.hpp"
#include "uavsim/model/channel.hpp"
#include "uavsim/model/data_buffer.hpp"
#include "uavsim/model/priority.hpp"
#include "uavsim/model/uav_battery.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/model/propulsion.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/model/revenue.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/run_settings.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/run/training_engine.hpp"

namespace uavsim {

/// A node line of the scenario: where it stands, its service priority, and what it sets apart from the
/// [nodes] defaults (`node = 125 75 3 battery_j=5000 idle_power_w=0.01`).
struct NodeSpec {
  Position position_m{0.0, 0.0};  ///< x, y in metres
  int priority = 1;                          ///< 1 low .. 4 very high: what the UAV knows at the start
  std::map<std::string, double> overrides;  ///< [nodes] key -> value, for this node only
};

/// Everything about one node's energy and data, [nodes] defaults with its own overrides applied.
struct NodeParams {
  NodeEnergyParams energy;  ///< battery
  NodeDataParams data;      ///< buffer and generation
};

/// The largest fleet a scenario may have (fleet.uavs).
inline constexpr int kMaxFleetUavs = 64;

/// Everything a run needs; every default is the paper's (Table I, Sec. IV-A) or documented.
struct Scenario {
  std::string name = "unnamed";  ///< copied into the outputs
  std::vector<std::string> policies{"greedy", "double-q"};  ///< run in this order, each from the same start
  std::uint64_t seed = 1;  ///< each policy's generator is seeded from it and the policy's name
  std::string platform_file;  ///< SimGrid XML platform; empty: built in code from [radio]
  std::vector<std::string> plugins;  ///< policy plugins the file names (`plugin = PATH.so`), relative to its folder

  /// [uav]: the UAV's start, speed and propulsion.
  struct Uav {
    Position start_m{0.0, 0.0};  ///< start and base: the grid's bottom-left corner
    double speed_mps = 5.0;      ///< V, Table I
    RotaryWingParams rotor;      ///< P(V), Table I
    /// The longest hover over a node for its upload before the UAV gives up (a failed step). Not in the
    /// paper (its service time is negligible): twice the time to upload a TelosB-class mote's whole 1 MB
    /// flash at 250 kbit/s (32 s), so that it never cuts a real upload short.
    double hover_timeout_s = 60.0;
    UavBatteryParams battery;    ///< 18 minutes of hover (docs/dynamics.md)
    /// Level flight at this altitude, m (P(V) is level flight's, so it does not change the energy). Unset
    /// (NaN): 0 with the fixed radio model, kA2gDefaultAltitudeM with a2g (altitude_m()).
    double altitude_m = std::numeric_limits<double>::quiet_NaN();
  } uav;  ///< [uav]

  /// The UAV's altitude under model = a2g when [uav] altitude_m is not set: 100 m, a typical low-altitude
  /// platform (Al-Hourani et al.'s optimum for a few hundred metres of coverage in urban settings is of
  /// this order) and within the 120 m that most civil aviation rules allow.
  static constexpr double kA2gDefaultAltitudeM = 100.0;
  /// The altitude the UAV flies at: [uav] altitude_m, or its default for the radio model.
  double altitude_m() const {
    if (!std::isnan(uav.altitude_m)) return uav.altitude_m;
    return radio.model == RadioModel::a2g ? kA2gDefaultAltitudeM : 0.0;
  }

  std::vector<NodeSpec> nodes;  ///< node-1 .. node-n in file order

  /// [nodes]: what every node holds, apart from its position and priority.
  struct Nodes {
    double data_bytes = 0.0;  ///< buffered data per node at the start (0: the paper's negligible service)
    double generation_bps = 0.0;       ///< sensing data generated, bit/s (0: the paper's fixed data)
    double buffer_bytes = 1048576.0;   ///< node storage: a TelosB's 1 MB serial flash (ST M25P80)
    NodeEnergyParams energy;           ///< every node's battery
    PriorityThresholds priority_thresholds;  ///< residual fraction -> priority (quartiles)
  } node_settings;  ///< [nodes]

  /// [radio]: each node's uplink when the platform is built in code.
  struct Radio {
    RadioModel model = RadioModel::fixed;  ///< fixed (rate_bps) or a2g (the air-to-ground channel)
    double rate_bps = 250000.0;  ///< the fixed model's: IEEE 802.15.4 at 2.4 GHz, 250 kbit/s
    double latency_s = 0.0;      ///< per upload; 0 keeps the paper's negligible service time
    A2gParams a2g;               ///< the a2g model's: environment, frequency_hz, bandwidth_hz, tx_power_dbm, noise
    /// The shared medium: hovering over a node, the UAV also collects from the nodes waiting within range_m
    /// metres (horizontal) of it. 0: only the node below.
    double range_m = 0.0;
    /// The random channel (a2g only): what each upload draws instead of the mean (los, shadowing_db, fading,
    /// rician_k_db, coherence_s; model/random_channel.hpp). Nothing by default.
    ChannelRandomness randomness;
    /// Collection in flight (in_flight_range_m, rate_step_s; model/in_flight.hpp): the upload of the node
    /// flown to starts within this range. Off by default.
    InFlightSettings in_flight;
    /// Co-channel interference in a fleet (model/interference.hpp): C >= 1 channels, UAV k on (k - 1) mod C;
    /// 0: every UAV on a channel of its own (no interference).
    int channels = 0;
  } radio;  ///< [radio]

  /// [fleet]: how many UAVs, where they start, and how they share the nodes.
  struct Fleet {
    /// How the nodes are shared: one pool, each UAV claiming its next node when it is free, or parts fixed
    /// before the mission.
    enum class Mode { shared, partition };
    /// How the partition mode splits the nodes.
    enum class Partition { kmeans, sectors };
    int uavs = 1;                  ///< K; 1 is the paper's single UAV
    std::vector<Position> bases;   ///< one per UAV, or none: every UAV at uav.start_m
    Mode mode = Mode::shared;      ///< fleet.mode
    Partition partition = Partition::kmeans;  ///< fleet.partition (the partition mode's)
  } fleet;  ///< [fleet]

  /// Where UAV `uav` (0-based) starts: its fleet.base, or uav.start_m.
  Position base_of(int uav_index) const {
    return fleet.bases.empty() ? uav.start_m : fleet.bases.at(static_cast<std::size_t>(uav_index));
  }

  RevenueWeights revenue;  ///< [revenue] w1, w2, w3 (eq. 5)

  FaultPlan faults;  ///< [faults]: injected outages, in episode time; none by default

  /// [mission]: what a run is: independent episodes (the paper's experiments) or rounds of continuous
  /// operation (the paper's system model). run/'s own type (run_settings.hpp), which run_rounds takes.
  using Mission = MissionSettings;
  Mission mission;  ///< [mission]

  /// [training]: the schedule and the learning parameters.
  struct Training {
    TrainingSchedule schedule;  ///< 8000 episodes, epsilon 1 until 1000, 0 at 6400
    LearningParams learning;    ///< alpha 0.5, gamma 0.95
    TrainingEngine engine = TrainingEngine::simulation;  ///< where learners train (model: no SimGrid)
  } training;  ///< [training]

  /// Each registered policy's own section, by section name ("double_q"), defaults filled in.
  std::map<std::string, PolicyOptions> policy_options;
};

/// The decision problem of a scenario, node i uploading over `uplinks[i]` (its data, sensing and buffer
/// from node_params()).
DecisionProblem::Config problem_config(const Scenario& scenario, std::span<const Uplink> uplinks);
/// The decision problem of a scenario whose nodes upload over the [radio] links (radio_uplinks()).
DecisionProblem::Config problem_config(const Scenario& scenario);

/// What the runs of the scenario's policies take of it (make_policy_runs, run_policies, run_rounds): its
/// policies and their sections, the seed, [training] and [mission], and each node's priority thresholds and
/// battery capacity (node_params()).
RunSettings run_settings(const Scenario& scenario);

/// The radio channel of a scenario: [radio] model with its parameters, at the UAV's altitude.
Channel scenario_channel(const Scenario& scenario);

/// Every node's uplink when the platform is built from [radio]: its dedicated link, at the channel's rate right
/// above the node (the fixed rate_bps, or the a2g rate at the UAV's altitude).
std::vector<Uplink> radio_uplinks(const Scenario& scenario);

/// Node `index`'s energy and data parameters: the [nodes] defaults with its own overrides applied.
NodeParams node_params(const Scenario& scenario, int index);

/// Every node's scenario priority (1..4), node-1 first.
std::vector<int> scenario_priorities(const Scenario& scenario);

/// The [nodes] keys a node line may override for itself (data_bytes, battery_j, ...).
const std::vector<std::string>& node_override_keys();

}  // namespace uavsim
