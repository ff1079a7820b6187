#include "uavsim/run/rounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"

namespace uavsim {

namespace {

/// What the UAV knows of the nodes between rounds: only what their reports told it.
struct Knowledge {
  std::vector<int> priority;         // the priority to plan the next round with
  std::vector<int> failed_in_a_row;  // consecutive failed visits
  std::vector<bool> given_up;        // counted as dead: not planned any more
  std::vector<double> collected_s;   // when its data was last collected (the mission's start before)
  std::vector<double> emptied_s;     // when its buffer was last taken for an upload that completed: the arrival
  std::vector<double> left_bytes;    // what that upload left (the fraction of a byte); its initial data before

  /// What node `node` holds at `now_s` by the service model: what it had left at its last collection (its
  /// initial data before any) plus what it sensed since (a failed upload puts its data back: no change).
  double forecast_bytes(const DecisionProblem& problem, int node, double now_s) const {
    return problem.node(node).service.bytes_at(left_bytes[node], now_s - emptied_s[node]);
  }
};

/// Whether any node has data to upload: then each round is planned with what the nodes hold at its start.
bool has_data(const DecisionProblem& problem) {
  for (int i = 0; i < problem.node_count(); ++i) {
    const NodeService& s = problem.node(i).service;
    if (s.initial_bytes > 0.0 || s.generation_bps > 0.0) return true;
  }
  return false;
}

}  // namespace

void run_rounds(const RunSettings& settings, const DecisionProblem& problem, Policy& policy, World& world,
                PolicyRecord& record, TrainingMonitor* monitor) {
  const MissionSettings& mission = settings.mission;
  const int n = problem.node_count();
  const std::vector<double>& capacity_j = settings.node_capacity_j;
  if (static_cast<int>(capacity_j.size()) < n) {
    throw std::invalid_argument("run_rounds: RunSettings::node_capacity_j has " + std::to_string(capacity_j.size()) +
                                " entries for " + std::to_string(n) + " nodes");
  }

  world.reset();  // a fresh mission: nodes at their initial charge and data, a full battery
  const double mission_start_s = world.now_s();
  Knowledge known{{}, std::vector<int>(n, 0), std::vector<bool>(n, false), std::vector<double>(n, mission_start_s),
                  std::vector<double>(n, mission_start_s), {}};
  for (int i = 0; i < n; ++i) known.left_bytes.push_back(problem.node(i).service.initial_bytes);
  const bool forecast = has_data(problem);
  for (int i = 0; i < n; ++i) known.priority.push_back(problem.node(i).priority);
  double lost_before_bytes = 0.0;

  const EpisodeRunner runner(problem, settings.learning.gamma);
  EpisodeResult result;
  // Replanning: the paper's schedule shrunk to replan_episodes (epsilon 1 for the first 1/8, 0 from 4/5 on).
  ModelWorld planner(problem);
  const int replan = policy.learns() && mission.learning ? mission.replan_episodes : 0;
  const EpsilonSchedule replan_epsilon{replan / 8, replan * 4 / 5};
  std::vector<int> planned(n);
  for (int round = 1; round <= mission.rounds; ++round) {
    for (int i = 0; i < n; ++i) planned[i] = known.given_up[i] ? 0 : known.priority[i];
    StartData start_bytes;
    if (forecast) {
      auto bytes = std::make_shared<std::vector<double>>(n);
      for (int i = 0; i < n; ++i) (*bytes)[i] = known.forecast_bytes(problem, i, world.now_s());
      start_bytes = std::move(bytes);
    }
    const State initial = problem.initial_state(planned, 0, start_bytes);
    if (DecisionProblem::is_terminal(initial)) break;  // every node given up: nothing left to fly for

    for (int episode = 1; episode <= replan; ++episode) {
      runner.run_from(policy, planner, EpisodeContext{episode, replan_epsilon.at(episode), true}, initial, result);
    }

    RoundRecord& r = record.rounds.emplace_back();
    r.round = round;
    const double round_start_s = world.now_s();
    r.start_s = round_start_s - mission_start_s;
    r.planned_priority = planned;
    runner.run_round(policy, world, EpisodeContext{round, mission.epsilon, mission.learning && policy.learns()}, initial,
                     result);
    if (result.cut_short) {  // stopped during the round: it is not recorded
      record.rounds.pop_back();
      record.interrupted = true;
      break;
    }
    r.totals = result.totals;
    r.order = result.order;
    r.legs = result.legs;

    const int last_location = result.order.empty() ? 0 : result.order.back() + 1;
    const Visit home = world.fly_home(last_location);
    r.home_energy_j = home.energy_j;
    r.home_distance_m = home.distance_m;
    r.home_s = home.flight_s;

    // What the UAV learned, from what it collected.
    r.service_delay_s.assign(n, std::numeric_limits<double>::quiet_NaN());
    for (const LegRecord& leg : r.legs) {
      const int i = leg.node;
      if (leg.failure != ServiceFailure::none) {
        if (++known.failed_in_a_row[i] >= mission.drop_after_failures) known.given_up[i] = true;
        continue;
      }
      known.failed_in_a_row[i] = 0;
      known.collected_s[i] = round_start_s + leg.service_end_s;
      // A node uploads the whole bytes it holds when the UAV arrives; the fraction of a byte stays.
      known.left_bytes[i] = std::max(0.0, problem.bytes_at(initial, i, leg.arrive_s) - leg.uploaded_bytes);
      known.emptied_s[i] = round_start_s + leg.arrive_s;
      r.service_delay_s[i] = leg.service_end_s;
      r.collected_bytes += leg.uploaded_bytes;
      if (mission.priorities == MissionSettings::Priorities::residual && std::isfinite(leg.reported_residual_j)) {
        known.priority[i] = settings.priority_thresholds.priority_of(leg.reported_residual_j / capacity_j[i]);
      }
    }

    // The round's end, as it is (ground truth, for the metrics).
    const double end_s = world.now_s();
    double lost_bytes = 0.0;
    for (int i = 0; i < n; ++i) {
      const NodeReading reading = world.read_node(i);
      r.nodes_alive += reading.alive;
      r.nodes_given_up += known.given_up[i];
      lost_bytes += reading.lost_bytes;
      r.age_of_information_s.push_back(end_s - known.collected_s[i]);
    }
    r.lost_bytes = lost_bytes - lost_before_bytes;
    lost_before_bytes = lost_bytes;

    if (monitor != nullptr) {
      monitor->on_episode(record.policy, round, mission.rounds);
      if (monitor->stop_requested()) {
        record.interrupted = true;
        break;
      }
    }
    if (round < mission.rounds) world.wait_s(mission.round_interval_s);
  }
  for (int i = 0; i < n; ++i) record.nodes_at_end.push_back(world.read_node(i));
}

}  // namespace uavsim
