// The settings table. Each key is declared once with its check (real(), integer(), choice(), flag() and the
// keys whose values have a grammar of their own: nodes.node, [faults], priority_thresholds); defaults are
// Scenario's own (scenario.hpp), shown by --help through Setting::show.

#include "scenario/settings_schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scenario/values.hpp"
#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"

namespace uavsim::reader {

namespace po = boost::program_options;

namespace {

const Bounds kAny{};
const Bounds kPositive{0.0, INFINITY, true, false};
const Bounds kNonNegative{0.0, INFINITY, false, false};


template <class Access>
Setting real(std::string key, std::string help, Access access, Bounds bounds) {
  auto show = [access](const Scenario& s) { return shortest_text(access(s)); };
  auto apply = [access, bounds, key](Scenario& s, const std::vector<std::string>& values) {
    access(s) = checked_real(key, values.back(), bounds);
  };
  return {std::move(key), std::move(help), show, apply};
}

template <class Access>
Setting integer(std::string key, std::string help, Access access, long long min, long long max) {
  auto show = [access](const Scenario& s) { return std::to_string(access(s)); };
  auto apply = [access, min, max, key](Scenario& s, const std::vector<std::string>& values) {
    access(s) = static_cast<std::remove_reference_t<decltype(access(s))>>(checked_integer(key, values.back(), min, max));
  };
  return {std::move(key), std::move(help), show, apply};
}

/// A key whose value is one of `names`, each naming a value of an enum.
template <class Access, class Enum>
Setting choice(std::string key, std::string help, Access access, std::vector<std::pair<std::string, Enum>> names) {
  auto show = [access, names](const Scenario& s) {
    for (const auto& [name, value] : names) {
      if (value == access(s)) return name;
    }
    return std::string();
  };
  std::vector<std::string> listed;
  for (const auto& [name, value] : names) listed.push_back(name);
  auto apply = [access, names, listed, key](Scenario& s, const std::vector<std::string>& values) {
    access(s) = names[checked_choice(key, values.back(), listed)].second;
  };
  return {std::move(key), std::move(help), show, apply};
}

template <class Access>
Setting flag(std::string key, std::string help, Access access) {
  return choice(std::move(key), std::move(help), access, std::vector<std::pair<std::string, bool>>{{"true", true}, {"false", false}});
}

/// A [faults] key: one outage per line, 'NODE [FROM_S [UNTIL_S]]' (from the episode's start, until its
/// end by default). The lines of one key replace that kind's list (the command line replaces the file's).
/// The table applies nodes.node first, so the node can be checked here.
Setting fault_setting(FaultKind kind, const std::string& what) {
  std::string key = std::string("faults.") + fault_key(kind);
  auto apply = [kind, key](Scenario& s, const std::vector<std::string>& values) {
    std::vector<Fault> kept;
    for (const Fault& f : s.faults.faults()) {
      if (f.kind != kind) kept.push_back(f);
    }
    s.faults = FaultPlan(std::move(kept));
    for (const std::string& text : values) {
      const auto parts = split(text, ' ');
      if (parts.empty() || parts.size() > 3) throw SettingError(key, text, "expected 'NODE [FROM_S [UNTIL_S]]'");
      const long long node = parse_integer(key, parts[0]);
      if (node < 1 || (!s.nodes.empty() && node > static_cast<long long>(s.nodes.size()))) {
        throw SettingError(key, text, "node " + parts[0] + " is not one of the scenario's nodes 1.." +
                                          std::to_string(s.nodes.size()));
      }
      Fault fault;
      fault.kind = kind;
      fault.node = static_cast<int>(node - 1);
      if (parts.size() > 1) fault.from_s = parse_real(key, parts[1]);
      if (parts.size() > 2) fault.until_s = parse_real(key, parts[2]);
      if (fault.from_s < 0.0) throw SettingError(key, text, "FROM_S must be >= 0");
      if (!(fault.until_s > fault.from_s)) throw SettingError(key, text, "UNTIL_S must be > FROM_S");
      s.faults.add(fault);
    }
  };
  return {std::move(key), "a " + what + ": 'NODE [FROM_S [UNTIL_S]]', one line each",
          [](const Scenario&) { return std::string(); }, apply, true};
}

/// A node line: 'x_m y_m priority [key=value ...]'. Each key=value is checked as the [nodes] key of the
/// same name would be.
NodeSpec parse_node(const std::string& text) {
  const auto parts = split(text, ' ');
  if (parts.size() < 3) throw SettingError("nodes.node", text, "expected 'x_m y_m priority [key=value ...]'");
  NodeSpec spec;
  spec.position_m = {parse_real("nodes.node", parts[0]), parse_real("nodes.node", parts[1])};
  const long long priority = parse_integer("nodes.node", parts[2]);
  if (priority < 1 || priority > kMaxPriority) throw SettingError("nodes.node", text, "priority must be 1..4");
  spec.priority = static_cast<int>(priority);
  const auto& keys = node_override_keys();
  for (std::size_t i = 3; i < parts.size(); ++i) {
    const auto equals = parts[i].find('=');
    const std::string key = parts[i].substr(0, equals);
    if (equals == std::string::npos || std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string listed;
      for (const auto& k : keys) listed += (listed.empty() ? "" : ", ") + k;
      throw SettingError("nodes.node", text, "'" + parts[i] + "' is not key=value with a key among " + listed);
    }
    const std::string value = parts[i].substr(equals + 1);
    try {
      Scenario scratch;
      setting("nodes." + key).apply(scratch, {value});
    } catch (const SettingError& e) {
      throw SettingError("nodes.node", text, key + ": " + e.problem());
    }
    spec.overrides[key] = parse_real("nodes.node", value);
  }
  return spec;
}

}  // namespace

const Setting& setting(const std::string& key) {
  for (const Setting& s : settings()) {
    if (s.key == key) return s;
  }
  throw std::logic_error("no setting " + key);
}

namespace {

// Each section's keys, in the order uavsim --help lists them.

// The keys of the run: its name, its policies, its seed, the platform, the plugins.
void add_run_settings(std::vector<Setting>& t) {
  t.push_back({"name", "scenario name, copied into the outputs", [](const Scenario& s) { return s.name; },
               [](Scenario& s, const std::vector<std::string>& v) { s.name = v.back(); }});
  t.push_back({"policy", "policies to run, comma-separated, each from the same initial state (help: list them)",
               [](const Scenario& s) {
                 std::string out;
                 for (const auto& p : s.policies) out += (out.empty() ? "" : ",") + p;
                 return out;
               },
               [](Scenario& s, const std::vector<std::string>& v) {
                 s.policies = split(v.back(), ',');
                 if (s.policies.empty()) throw SettingError("policy", v.back(), "names no policy");
                 for (const auto& p : s.policies) {
                   if (p != "help" && PolicyRegistry::global().find(p) == nullptr) {
                     throw SettingError("policy", v.back(),
                                        "unknown policy '" + p + "': valid policies are " + PolicyRegistry::global().names());
                   }
                 }
               }});
  t.push_back(integer("seed", "seed of the run's random generator", [](auto& s) -> auto& { return s.seed; }, 0,
                      std::numeric_limits<long long>::max()));
  t.push_back({"platform", "SimGrid XML platform with hosts uav and node-1..node-n (default: built from [radio])",
               [](const Scenario& s) { return s.platform_file; },
               [](Scenario& s, const std::vector<std::string>& v) { s.platform_file = v.back(); }});
  t.push_back({"plugin",
               "a policy plugin to load, PATH.so relative to the scenario file (one line each; --plugin=PATH "
               "on the command line)",
               [](const Scenario&) { return std::string(); },
               [](Scenario& s, const std::vector<std::string>& v) {
                 for (const std::string& path : v) {
                   if (trim(path).empty()) throw SettingError("plugin", path, "needs a path: plugin = PATH.so");
                 }
                 s.plugins = v;
               },
               true});
}

// The keys of the UAV: its start, speed, battery, rotor (Table I) and hover.
void add_uav_settings(std::vector<Setting>& t) {
  t.push_back({"uav.start_m", "start and base of the UAV, 'x y' in metres",
               [](const Scenario& s) { return shortest_text(s.uav.start_m.x()) + " " + shortest_text(s.uav.start_m.y()); },
               [](Scenario& s, const std::vector<std::string>& v) { s.uav.start_m = parse_position("uav.start_m", v.back()); }});
  t.push_back(real("uav.speed_mps", "cruise speed V, m/s", [](auto& s) -> auto& { return s.uav.speed_mps; }, kPositive));
  t.push_back(real("uav.battery_j", "UAV battery capacity, J (P(0) x 18 min)",
                   [](auto& s) -> auto& { return s.uav.battery.capacity_j; }, kPositive));
  t.push_back(real("uav.reserve_j", "UAV energy never planned into, J",
                   [](auto& s) -> auto& { return s.uav.battery.reserve_j; }, kNonNegative));
  t.push_back(real("uav.swap_time_s", "on the ground at the base to swap the UAV's battery, s",
                   [](auto& s) -> auto& { return s.uav.battery.swap_time_s; }, kNonNegative));
  // P(V)'s rotor parameters (Table I), one real of the rotor each.
  const struct RotorKey {
    const char* key;
    const char* help;
    double RotaryWingParams::*field;
    Bounds bounds;
  } rotor_keys[] = {
      {"uav.blade_profile_power_w", "P0, blade profile power in hover, W", &RotaryWingParams::blade_profile_power_w,
       kNonNegative},
      {"uav.induced_power_w", "Pi, induced power in hover, W", &RotaryWingParams::induced_power_w, kNonNegative},
      {"uav.tip_speed_mps", "U, tip speed of the rotor blade, m/s", &RotaryWingParams::tip_speed_mps, kPositive},
      {"uav.mean_induced_velocity_mps", "v0, mean rotor induced velocity in hover, m/s",
       &RotaryWingParams::mean_induced_velocity_mps, kPositive},
      {"uav.fuselage_drag_ratio", "d0, fuselage drag ratio", &RotaryWingParams::fuselage_drag_ratio, kNonNegative},
      {"uav.air_density_kgpm3", "rho, air density, kg/m^3", &RotaryWingParams::air_density_kgpm3, kNonNegative},
      {"uav.rotor_solidity", "s, rotor solidity", &RotaryWingParams::rotor_solidity, kNonNegative},
      {"uav.rotor_disc_area_m2", "A, rotor disc area, m^2", &RotaryWingParams::rotor_disc_area_m2, kNonNegative},
  };
  for (const RotorKey& r : rotor_keys) {
    t.push_back(real(r.key, r.help, [field = r.field](auto& s) -> auto& { return s.uav.rotor.*field; }, r.bounds));
  }

  t.push_back(real("uav.hover_timeout_s", "longest hover over a node for its upload before giving up, s",
                   [](auto& s) -> auto& { return s.uav.hover_timeout_s; }, kPositive));
  t.push_back({"uav.altitude_m",
               "altitude of level flight, m (default: 0 with radio.model = fixed, " +
                   shortest_text(Scenario::kA2gDefaultAltitudeM) + " with a2g)",
               [](const Scenario& s) { return std::isnan(s.uav.altitude_m) ? std::string() : shortest_text(s.uav.altitude_m); },
               [](Scenario& s, const std::vector<std::string>& v) {
                 const double m = parse_real("uav.altitude_m", v.back());
                 if (!(m >= 0.0)) throw SettingError("uav.altitude_m", v.back(), "must be >= 0");
                 s.uav.altitude_m = m;
               }});
}

// The keys of the nodes: each node, the data, batteries and priorities of all.
void add_node_settings(std::vector<Setting>& t) {
  Setting node{"nodes.node",
               "a node: 'x_m y_m priority [key=value ...]' (priority 1..4; keys: any of [nodes] data_bytes, "
               "generation_bps, buffer_bytes, battery_j, initial_j, idle_power_w, tx_power_w for this node); one line "
               "per node, node-1 first",
               [](const Scenario&) { return std::string(); },
               [](Scenario& s, const std::vector<std::string>& values) {
                 s.nodes.clear();
                 for (const std::string& text : values) s.nodes.push_back(parse_node(text));
               },
               true};
  t.push_back(node);
  t.push_back(real("nodes.data_bytes", "data in each node's buffer at the start, bytes (0: the paper's negligible service time)",
                   [](auto& s) -> auto& { return s.node_settings.data_bytes; }, kNonNegative));
  t.push_back(real("nodes.battery_j", "node battery capacity, J",
                   [](auto& s) -> auto& { return s.node_settings.energy.capacity_j; }, kPositive));
  t.push_back(real("nodes.idle_power_w", "node power while sensing (not transmitting), W",
                   [](auto& s) -> auto& { return s.node_settings.energy.idle_power_w; }, kNonNegative));
  t.push_back(real("nodes.tx_power_w", "node power while uploading, W",
                   [](auto& s) -> auto& { return s.node_settings.energy.tx_power_w; }, kNonNegative));

  t.push_back(real("nodes.generation_bps", "sensing data generated into the buffer, bit/s (0: fixed data)",
                   [](auto& s) -> auto& { return s.node_settings.generation_bps; }, kNonNegative));
  t.push_back(real("nodes.buffer_bytes", "node buffer; what does not fit is lost, bytes",
                   [](auto& s) -> auto& { return s.node_settings.buffer_bytes; }, kPositive));
  t.push_back({"nodes.initial_j", "node charge at the start, J (default: full)",
               [](const Scenario& s) {
                 return std::isnan(s.node_settings.energy.initial_j) ? std::string() : shortest_text(s.node_settings.energy.initial_j);
               },
               [](Scenario& s, const std::vector<std::string>& v) {
                 const double j = parse_real("nodes.initial_j", v.back());
                 if (j < 0.0) throw SettingError("nodes.initial_j", v.back(), "must be >= 0");
                 s.node_settings.energy.initial_j = j;
               }});
  t.push_back({"nodes.priority_thresholds",
               "residual fractions above which a node's priority is 1, 2, 3 (else 4): 'low medium high'",
               [](const Scenario& s) {
                 const PriorityThresholds& p = s.node_settings.priority_thresholds;
                 return shortest_text(p.low_above) + " " + shortest_text(p.medium_above) + " " + shortest_text(p.high_above);
               },
               [](Scenario& s, const std::vector<std::string>& v) {
                 const auto parts = split(v.back(), ' ');
                 const std::string key = "nodes.priority_thresholds";
                 if (parts.size() != 3) throw SettingError(key, v.back(), "expected three fractions 'low medium high'");
                 const PriorityThresholds p{parse_real(key, parts[0]), parse_real(key, parts[1]), parse_real(key, parts[2])};
                 if (!p.valid()) throw SettingError(key, v.back(), "must satisfy 1 >= low > medium > high >= 0");
                 s.node_settings.priority_thresholds = p;
               }});
}

// The keys of the radio: the links' model, rates, channel, shared medium, randomness, interference.
void add_radio_settings(std::vector<Setting>& t) {
  t.push_back(choice("radio.model",
                     "fixed: every uplink at rate_bps; a2g: the air-to-ground channel (Al-Hourani et al. 2014) at "
                     "the UAV's altitude",
                     [](auto& s) -> auto& { return s.radio.model; },
                     std::vector<std::pair<std::string, RadioModel>>{{"fixed", RadioModel::fixed}, {"a2g", RadioModel::a2g}}));
  t.push_back(real("radio.rate_bps", "rate of each node's radio link, bit/s (radio.model = fixed)",
                   [](auto& s) -> auto& { return s.radio.rate_bps; }, kPositive));
  t.push_back(real("radio.latency_s", "latency of each node's radio link, s",
                   [](auto& s) -> auto& { return s.radio.latency_s; }, kNonNegative));
  std::vector<std::pair<std::string, A2gEnvironment>> environments;
  for (A2gEnvironment e : {A2gEnvironment::suburban, A2gEnvironment::urban, A2gEnvironment::dense_urban,
                           A2gEnvironment::high_rise}) {
    environments.emplace_back(a2g_environment_name(e), e);
  }
  t.push_back(choice("radio.environment", "a2g: the environment, which sets the line-of-sight sigmoid and excess losses",
                     [](auto& s) -> auto& { return s.radio.a2g.environment; }, environments));
  t.push_back(real("radio.frequency_hz", "a2g: carrier frequency, Hz", [](auto& s) -> auto& { return s.radio.a2g.frequency_hz; },
                   kPositive));
  t.push_back(real("radio.bandwidth_hz", "a2g: bandwidth of the uplink, Hz",
                   [](auto& s) -> auto& { return s.radio.a2g.bandwidth_hz; }, kPositive));
  t.push_back(real("radio.tx_power_dbm", "a2g: the nodes' transmit power, dBm",
                   [](auto& s) -> auto& { return s.radio.a2g.tx_power_dbm; }, kAny));
  t.push_back(real("radio.noise_dbm_per_hz", "a2g: noise power spectral density, dBm/Hz",
                   [](auto& s) -> auto& { return s.radio.a2g.noise_dbm_per_hz; }, kAny));
  t.push_back(real("radio.range_m",
                   "the shared medium: hovering over a node, also collect from the waiting nodes within this many "
                   "metres (horizontal); 0: only the node below",
                   [](auto& s) -> auto& { return s.radio.range_m; }, kNonNegative));
  t.push_back(choice("radio.los",
                     "a2g: mean: every upload at the P_LoS-weighted excess loss; random: each upload draws line of "
                     "sight with probability P_LoS(theta) and takes eta_LoS or eta_NLoS",
                     [](auto& s) -> auto& { return s.radio.randomness.los; },
                     std::vector<std::pair<std::string, LosDraw>>{{"mean", LosDraw::mean}, {"random", LosDraw::random}}));
  t.push_back(real("radio.shadowing_db", "a2g: sigma of the log-normal shadowing drawn once per upload, dB (0: none)",
                   [](auto& s) -> auto& { return s.radio.randomness.shadowing_db; }, Bounds{0.0, 40.0}));
  t.push_back(choice("radio.fading",
                     "a2g: block fading of each upload: none, rayleigh, or rician (a new power gain per coherence_s)",
                     [](auto& s) -> auto& { return s.radio.randomness.fading; },
                     std::vector<std::pair<std::string, Fading>>{
                         {"none", Fading::none}, {"rayleigh", Fading::rayleigh}, {"rician", Fading::rician}}));
  t.push_back(real("radio.rician_k_db", "a2g, fading = rician: the K factor, dB (with los = random, NLoS uploads are Rayleigh)",
                   [](auto& s) -> auto& { return s.radio.randomness.rician_k_db; }, Bounds{-30.0, 40.0}));
  t.push_back(real("radio.in_flight_range_m",
                   "collection in flight: the upload of the node flown to starts when the UAV is within this "
                   "horizontal distance of it, and goes on through the flight; 0: on arrival (hover only)",
                   [](auto& s) -> auto& { return s.radio.in_flight.range_m; }, kNonNegative));
  t.push_back(real("radio.rate_step_s",
                   "collection in flight: the rate is held for steps of this length from the upload's start, each "
                   "at the UAV's position at the step's middle, s",
                   [](auto& s) -> auto& { return s.radio.in_flight.rate_step_s; }, Bounds{1e-3, 3600.0}));
  t.push_back(integer("radio.channels",
                      "a2g, a fleet: 0: each UAV on a channel of its own; C >= 1: UAV k on channel (k - 1) mod C, and "
                      "concurrent uploads to UAVs on one channel interfere (SINR)",
                      [](auto& s) -> auto& { return s.radio.channels; }, 0, kMaxFleetUavs));
  t.push_back(real("radio.coherence_s", "a2g, fading: the block over which the fading gain holds, s",
                   [](auto& s) -> auto& { return s.radio.randomness.coherence_s; }, Bounds{1e-3, 3600.0}));
}

// The keys of eq. 5's weights.
void add_revenue_settings(std::vector<Setting>& t) {
  t.push_back(real("revenue.w1", "w1, reward per priority level served", [](auto& s) -> auto& { return s.revenue.w1; }, kAny));
  t.push_back(real("revenue.w2", "w2, delay penalty per waiting priority level and second, 1/s",
                   [](auto& s) -> auto& { return s.revenue.w2; }, kAny));
  t.push_back(real("revenue.w3", "w3, energy penalty per joule, 1/J", [](auto& s) -> auto& { return s.revenue.w3; }, kAny));
}

// The keys of the mission: episodes or rounds.
void add_mission_settings(std::vector<Setting>& t) {
  using Mission = Scenario::Mission;
  t.push_back(choice("mission.mode", "episodes: independent episodes from the initial state; rounds: continuous operation",
                     [](auto& s) -> auto& { return s.mission.mode; },
                     std::vector<std::pair<std::string, Mission::Mode>>{{"episodes", Mission::Mode::episodes},
                                                                        {"rounds", Mission::Mode::rounds}}));
  t.push_back(integer("mission.rounds", "rounds mode: rounds after training", [](auto& s) -> auto& { return s.mission.rounds; },
                      1, 100000000));
  t.push_back(real("mission.round_interval_s", "rounds mode: landed at the base between rounds, s",
                   [](auto& s) -> auto& { return s.mission.round_interval_s; }, kNonNegative));
  t.push_back(real("mission.epsilon", "rounds mode: learners' exploration rate, in [0, 1]",
                   [](auto& s) -> auto& { return s.mission.epsilon; }, Bounds{0.0, 1.0, false, false}));
  t.push_back(flag("mission.learning", "rounds mode: learners go on learning (true) or are frozen (false)",
                   [](auto& s) -> auto& { return s.mission.learning; }));
  t.push_back(choice("mission.priorities",
                     "rounds mode: residual: from the residual energy each node last reported; fixed: the scenario's",
                     [](auto& s) -> auto& { return s.mission.priorities; },
                     std::vector<std::pair<std::string, Mission::Priorities>>{{"residual", Mission::Priorities::residual},
                                                                              {"fixed", Mission::Priorities::fixed}}));
  t.push_back(integer("mission.replan_episodes",
                      "rounds mode: learners train this many model episodes from the new priorities before each round",
                      [](auto& s) -> auto& { return s.mission.replan_episodes; }, 0, 100000000));
  t.push_back(integer("mission.drop_after_failures", "rounds mode: consecutive failed visits before a node counts as dead",
                      [](auto& s) -> auto& { return s.mission.drop_after_failures; }, 1, 1000000));
}

// The keys of training: the schedule, alpha, gamma, the engine.
void add_training_settings(std::vector<Setting>& t) {
  t.push_back(integer("training.episodes", "training episodes of each learning policy (0: evaluate only)",
                      [](auto& s) -> auto& { return s.training.schedule.episodes; }, 0, 100000000));
  t.push_back(integer("training.epsilon_hold", "episodes at epsilon = 1",
                      [](auto& s) -> auto& { return s.training.schedule.epsilon.hold_episodes; }, 0, 100000000));
  t.push_back(integer("training.epsilon_zero", "episode at which epsilon reaches 0, linearly from epsilon_hold",
                      [](auto& s) -> auto& { return s.training.schedule.epsilon.zero_episode; }, 0, 100000000));
  t.push_back(real("training.alpha", "learning rate alpha, in (0, 1]",
                   [](auto& s) -> auto& { return s.training.learning.alpha; }, Bounds{0.0, 1.0, true, false}));
  t.push_back(real("training.gamma", "discount factor gamma, in [0, 1]",
                   [](auto& s) -> auto& { return s.training.learning.gamma; }, Bounds{0.0, 1.0, false, false}));
  t.push_back({"training.engine",
               "where learning policies train: simulation (SimGrid actors) or model (the decision problem alone, "
               "no SimGrid); both evaluate in the simulation",
               [](const Scenario& s) { return std::string(training_engine_name(s.training.engine)); },
               [](Scenario& s, const std::vector<std::string>& v) {
                 for (TrainingEngine engine : {TrainingEngine::simulation, TrainingEngine::model}) {
                   if (v.back() == training_engine_name(engine)) {
                     s.training.engine = engine;
                     return;
                   }
                 }
                 throw SettingError("training.engine", v.back(), "must be simulation or model");
               }});
}

// The keys of the fleet: its UAVs, their bases, shared or partitioned nodes.
void add_fleet_settings(std::vector<Setting>& t) {
  using Fleet = Scenario::Fleet;
  t.push_back(integer("fleet.uavs", "UAVs of the fleet, each its own actor with its own battery and policy",
                      [](auto& s) -> auto& { return s.fleet.uavs; }, 1, kMaxFleetUavs));
  t.push_back({"fleet.base", "a UAV's base, 'x y' in metres: one line per UAV, or none (every UAV at uav.start_m)",
               [](const Scenario&) { return std::string(); },
               [](Scenario& s, const std::vector<std::string>& values) {
                 s.fleet.bases.clear();
                 for (const std::string& text : values) s.fleet.bases.push_back(parse_position("fleet.base", text));
               },
               true});
  t.push_back(choice("fleet.mode",
                     "shared: one pool, each free UAV claims its next node with its policy; partition: the nodes "
                     "split before the mission, each UAV serving its part",
                     [](auto& s) -> auto& { return s.fleet.mode; },
                     std::vector<std::pair<std::string, Fleet::Mode>>{{"shared", Fleet::Mode::shared},
                                                                      {"partition", Fleet::Mode::partition}}));
  t.push_back(choice("fleet.partition",
                     "the partition mode's split: kmeans (balanced k-means) or sectors (equal counts by angle around "
                     "the bases)",
                     [](auto& s) -> auto& { return s.fleet.partition; },
                     std::vector<std::pair<std::string, Fleet::Partition>>{{"kmeans", Fleet::Partition::kmeans},
                                                                           {"sectors", Fleet::Partition::sectors}}));
}

// The keys of the faults of each episode.
void add_fault_settings(std::vector<Setting>& t) {
  t.push_back(fault_setting(FaultKind::node_off, "node's host turned off over [FROM_S, UNTIL_S) of each episode"));
  t.push_back(fault_setting(FaultKind::link_down, "node's radio link down over [FROM_S, UNTIL_S) of each episode"));
  t.push_back(fault_setting(FaultKind::silent, "node does not answer the UAV over [FROM_S, UNTIL_S) of each episode"));
}

}  // namespace

const std::vector<Setting>& settings() {
  static const std::vector<Setting> table = [] {
    std::vector<Setting> t;
    for (auto add : {add_run_settings, add_uav_settings, add_node_settings, add_radio_settings, add_revenue_settings,
                     add_mission_settings, add_training_settings, add_fleet_settings, add_fault_settings}) {
      add(t);
    }
    return t;
  }();
  return table;
}

/// Every policy section key: "double_q.selector" -> its declaration.
std::vector<std::pair<std::string, const PolicyOption*>> policy_keys() {
  std::vector<std::pair<std::string, const PolicyOption*>> keys;
  for (const PolicyInfo* info : PolicyRegistry::global().all()) {
    for (const PolicyOption& option : info->options) {
      keys.emplace_back(PolicyRegistry::section_of(info->name) + "." + option.key, &option);
    }
  }
  return keys;
}

po::options_description key_options() {
  po::options_description keys("Scenario keys");
  for (const Setting& s : settings()) {
    if (s.repeated) {
      keys.add_options()(s.key.c_str(), po::value<std::vector<std::string>>(), s.help.c_str());
    } else {
      keys.add_options()(s.key.c_str(), po::value<std::string>(), s.help.c_str());
    }
  }
  for (const auto& [key, option] : policy_keys()) {
    keys.add_options()(key.c_str(), po::value<std::string>(), option->help.c_str());
  }
  return keys;
}

}  // namespace uavsim::reader
