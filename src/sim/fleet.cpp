// The fleet's actors: between episodes they meet at a barrier, where the coordinator (one of them, UAV 1)
// resets the nodes, the faults and the board and keeps the fleet's records; within an episode each flies on
// its own (fleet.hpp).

#include "uavsim/sim/fleet.hpp"

#include <simgrid/s4u.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "uavsim/model/partition.hpp"
#include "uavsim/policy/ils_policy.hpp"

namespace sg4 = simgrid::s4u;

namespace uavsim {

std::vector<int> fleet_owners(const Scenario& scenario) {
  if (scenario.fleet.mode != Scenario::Fleet::Mode::partition) return {};
  std::vector<Position> nodes_m, bases_m;
  for (const NodeSpec& n : scenario.nodes) nodes_m.push_back(n.position_m);
  for (int k = 0; k < scenario.fleet.uavs; ++k) bases_m.push_back(scenario.base_of(k));
  return scenario.fleet.partition == Scenario::Fleet::Partition::kmeans ? partition_kmeans(nodes_m, bases_m)
                                                                      : partition_sectors(nodes_m, bases_m);
}

Fleet::Fleet(const Scenario& scenario, std::vector<const DecisionProblem*> problems, std::vector<sg4::Host*> hosts,
             std::vector<SensorNode*> nodes, std::vector<sg4::Link*> radios, FaultInjector* faults,
             std::vector<std::vector<PolicyRun>*> runs, TrainingMonitor* monitor)
    : scenario_(scenario), problems_(std::move(problems)), hosts_(std::move(hosts)), nodes_(std::move(nodes)),
      faults_(faults), runs_(std::move(runs)), monitor_(monitor), owners_(fleet_owners(scenario)),
      board_(scenario_priorities(scenario), static_cast<int>(problems_.size()), owners_),
      barrier_(sg4::Barrier::create(static_cast<unsigned>(problems_.size()))), results_(problems_.size()),
      failures_(problems_.size()), finished_(problems_.size(), false) {
  const std::size_t k = problems_.size();
  if (hosts_.size() != k || runs_.size() != k) throw std::logic_error("a fleet needs a host and policies per UAV");
  // A planning policy's UAVs plan within one budget of the run, each past the nodes the others take.
  for (std::size_t p = 0; k > 1 && p < runs_[0]->size(); ++p) {
    std::vector<IlsPolicy*> ils;
    for (std::size_t u = 0; u < k; ++u) {
      if (auto* policy = dynamic_cast<IlsPolicy*>((*runs_[u])[p].policy.get())) ils.push_back(policy);
    }
    if (ils.size() == k) IlsPolicy::join_fleet(ils, scenario.fleet.mode == Scenario::Fleet::Mode::shared);
  }
  for (std::size_t u = 0; u < k; ++u) {
    // The coordinator's world resets the nodes and the faults; the others only their own battery.
    worlds_.push_back(std::make_unique<SimulatedWorld>(*problems_[u], nodes_, u == kCoordinator ? faults_ : nullptr,
                                                       static_cast<int>(u)));
    SimulatedWorld& world = *worlds_.back();
    world.share_visit_counter(&visits_);
    if (problems_[u]->config().channel.random() || problems_[u]->collects_in_flight() || scenario.radio.channels > 0) {
      world.set_radio_links(radios);  // the links whose bandwidth changes during uploads
    }
    if (scenario.radio.channels > 0) {
      if (!co_channel_) {
        std::vector<Position> nodes_m;
        for (const NodeSpec& n : scenario.nodes) nodes_m.push_back(n.position_m);
        co_channel_ = std::make_unique<CoChannelMedium>(problems_[u]->config().channel, radios, std::move(nodes_m));
      }
      world.set_co_channel(co_channel_.get(), static_cast<int>(u) % scenario.radio.channels);
    }
    if (problems_[u]->shares_medium()) {
      world.set_radio_links(radios);
      const int uav = static_cast<int>(u);
      world.set_range_claims([this, uav](int node) { return board_.visible(uav, node); },
                             [this, uav](int node) { board_.claim(uav, node); });
    }
  }
}

Fleet::~Fleet() = default;

void Fleet::start() {
  for (std::size_t u = 0; u < problems_.size(); ++u) {
    const int uav = static_cast<int>(u);
    sg4::Actor::create("uav-" + std::to_string(uav + 1), hosts_[u], [this, uav] {
      try {
        mission(uav);
        finished_[uav] = true;
      } catch (const simgrid::ForcefulKillException&) {
        throw;  // SimGrid unwinding the actor: an actor must never survive it
      } catch (...) {
        failures_[uav] = std::current_exception();
      }
    });
  }
}

void Fleet::check_finished() const {
  for (const std::exception_ptr& failure : failures_) {
    if (failure) std::rethrow_exception(failure);
  }
  for (bool finished : finished_) {
    if (!finished) throw std::runtime_error("the simulation ended before the fleet finished its mission (deadlock)");
  }
}

void Fleet::mission(int uav) {
  for (std::size_t p = 0; p < runs_[uav]->size(); ++p) run_policy(uav, p);
}

bool Fleet::begin_episode(int uav) {
  barrier_->wait();
  if (stop_) return false;
  if (coordinates(uav)) {
    board_.reset();
    worlds_[uav]->reset();  // every node, the faults, its battery
    episode_start_s_ = sg4::Engine::get_clock();
  } else {
    worlds_[uav]->reset_battery();
  }
  barrier_->wait();
  return true;
}

bool Fleet::cut_short() const {
  return std::any_of(results_.begin(), results_.end(), [](const FleetEpisodeResult& r) { return r.cut_short; });
}

void Fleet::run_policy(int uav, std::size_t p) {
  PolicyRun& run = (*runs_[uav])[p];
  PolicyRecord& record = *(*runs_[kCoordinator])[p].record;  // the fleet's one record of the policy
  if (!start_policy(uav, record)) return;
  train_policy(uav, run, record);
  evaluate_policy(uav, p, run, record);
}

bool Fleet::start_policy(int uav, PolicyRecord& record) {
  // Once stopped, the runs that follow never start: interrupted too, with nothing recorded (as for one UAV).
  barrier_->wait();
  if (coordinates(uav)) {
    stop_ = stop_ || (monitor_ != nullptr && monitor_->stop_requested());
    if (stop_) record.interrupted = true;
    record.training_engine = TrainingEngine::simulation;
  }
  barrier_->wait();
  return !stop_;
}

void Fleet::train_policy(int uav, PolicyRun& run, PolicyRecord& record) {
  const TrainingSchedule& schedule = scenario_.training.schedule;
  const int episodes = run.policy->learns() ? schedule.episodes : 0;
  const auto wall_start = std::chrono::steady_clock::now();
  if (coordinates(uav)) record.episodes.reserve(static_cast<std::size_t>(episodes) * problems_.size());
  for (int episode = 1; episode <= episodes; ++episode) {
    if (!begin_episode(uav)) break;
    const EpisodeContext context{episode, schedule.epsilon.at(episode), true};
    run_fleet_episode(*problems_[uav], scenario_.training.learning.gamma, uav, board_, *run.policy, *worlds_[uav],
                      context, episode_start_s_, false, results_[uav]);
    barrier_->wait();  // every UAV's episode is over; the next begin_episode waits for the records
    if (coordinates(uav)) record_training_episode(record, context, episodes);
  }
  if (coordinates(uav)) {
    record.training_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  }
}

void Fleet::record_training_episode(PolicyRecord& record, const EpisodeContext& context, int episodes) {
  if (cut_short()) {  // stopped during the episode: not recorded; every UAV's next begin_episode says stop
    record.interrupted = true;
    stop_ = true;
    return;
  }
  for (std::size_t u = 0; u < results_.size(); ++u) {
    record.add_training_episode(context.episode, static_cast<int>(u), context.epsilon, results_[u].totals,
                                results_[u].order);
  }
  if (monitor_ != nullptr) {
    monitor_->on_episode(record.policy, context.episode, episodes);
    if (monitor_->stop_requested()) {
      record.interrupted = true;
      stop_ = true;
    }
  }
}

void Fleet::evaluate_policy(int uav, std::size_t p, PolicyRun& run, PolicyRecord& record) {
  // The whole fleet, exploration off, learning frozen, from the initial state.
  if (!begin_episode(uav)) {
    if (coordinates(uav)) record.info = run.policy->info();
    return;
  }
  run_fleet_episode(*problems_[uav], scenario_.training.learning.gamma, uav, board_, *run.policy, *worlds_[uav],
                    EpisodeContext{0, 0.0, false}, episode_start_s_, true, results_[uav]);
  barrier_->wait();
  if (!coordinates(uav)) return;
  if (cut_short()) {  // stopped during the evaluation (a plan, say): no evaluation
    record.interrupted = true;
    stop_ = true;
  } else {
    record_evaluation(p, record);
  }
  record.info = run.policy->info();
}

void Fleet::record_evaluation(std::size_t p, PolicyRecord& record) {
  Evaluation& evaluation = record.evaluation;
  evaluation = Evaluation{};
  std::vector<LegRecord> legs;
  for (const FleetEpisodeResult& r : results_) legs.insert(legs.end(), r.legs.begin(), r.legs.end());
  std::stable_sort(legs.begin(), legs.end(), [](const LegRecord& a, const LegRecord& b) {
    return a.depart_s < b.depart_s || (a.depart_s == b.depart_s && a.uav < b.uav);
  });
  double makespan_s = 0.0;
  for (const LegRecord& leg : legs) {
    evaluation.order.push_back(leg.node);
    makespan_s = std::max(makespan_s, leg.service_end_s);
  }
  record.uavs.clear();
  for (std::size_t u = 0; u < results_.size(); ++u) {
    const FleetEpisodeResult& r = results_[u];
    EpisodeTotals& t = evaluation.totals;
    t.revenue += r.totals.revenue;
    t.discounted_return += r.totals.discounted_return;
    t.energy_j += r.totals.energy_j;
    t.distance_m += r.totals.distance_m;
    t.decisions += r.totals.decisions;
    t.failures += r.totals.failures;
    t.battery_swaps += r.totals.battery_swaps;
    UavRecord& uav_record = record.uavs.emplace_back();
    uav_record.base_m = problems_[u]->position_of(0);
    uav_record.totals = r.totals;
    uav_record.order = r.order;
    uav_record.collected_in_range = r.collected_in_range;
    uav_record.info = (*runs_[u])[p].policy->info();
    for (int i = 0; i < static_cast<int>(owners_.size()); ++i) {
      if (owners_[i] == static_cast<int>(u)) uav_record.part.push_back(i);
    }
  }
  evaluation.totals.duration_s = makespan_s;
  record.makespan_s = makespan_s;
  evaluation.service_delay_s.assign(board_.node_count(), std::numeric_limits<double>::quiet_NaN());
  record_service_delays(legs, evaluation.service_delay_s);
  evaluation.legs = std::move(legs);
  record.nodes_at_end.clear();
  for (int i = 0; i < board_.node_count(); ++i) record.nodes_at_end.push_back(worlds_[kCoordinator]->read_node(i));
}

}  // namespace uavsim
