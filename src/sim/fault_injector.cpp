#include "uavsim/sim/fault_injector.hpp"

#include <simgrid/s4u.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "uavsim/common/errors.hpp"

namespace sg4 = simgrid::s4u;

namespace uavsim {

FaultInjector::FaultInjector(const FaultPlan& plan, const std::vector<SensorNode*>& nodes, sg4::Host* uav)
    : nodes_(nodes), routes_(nodes.size()), uav_(uav), off_count_(nodes.size(), 0), silent_count_(nodes.size(), 0),
      wake_(sg4::Semaphore::create(0)) {
  for (const Fault& f : plan.faults()) {
    if (f.node < 0 || f.node >= static_cast<int>(nodes.size())) {
      throw SettingError(std::string("faults.") + fault_key(f.kind), std::to_string(f.node + 1),
                         "no such node: the scenario has nodes 1.." + std::to_string(nodes.size()));
    }
    events_.push_back({f.from_s, f.kind, f.node, true});
    if (std::isfinite(f.until_s)) events_.push_back({f.until_s, f.kind, f.node, false});
    if (f.kind != FaultKind::link_down || !routes_[f.node].empty()) continue;
    std::vector<sg4::Link*> route;
    double latency_s = 0.0;
    nodes_[f.node]->host()->route_to(uav_, route, &latency_s);
    for (sg4::Link* link : route) {
      auto known = std::find(links_.begin(), links_.end(), link);
      routes_[f.node].push_back(static_cast<int>(known - links_.begin()));
      if (known == links_.end()) links_.push_back(link);
    }
  }
  link_down_count_.assign(links_.size(), 0);
  // By time; at the same time, in plan order.
  std::stable_sort(events_.begin(), events_.end(), [](const Event& a, const Event& b) { return a.at_s < b.at_s; });
  next_event_ = events_.size();  // nothing to do before the first episode
}

void FaultInjector::start() {
  sg4::Actor::create("faults", uav_, [this] { run(); })->daemonize();
}

void FaultInjector::end_episode() {
  for (std::size_t node = 0; node < nodes_.size(); ++node) {
    if (off_count_[node] > 0) {
      off_count_[node] = 0;
      nodes_[node]->power_on();
    }
    if (silent_count_[node] > 0) {
      silent_count_[node] = 0;
      nodes_[node]->set_answering(true);
    }
  }
  for (std::size_t link = 0; link < links_.size(); ++link) {
    if (link_down_count_[link] > 0) {
      link_down_count_[link] = 0;
      links_[link]->turn_on();
    }
  }
  next_event_ = events_.size();
}

void FaultInjector::begin_episode() {
  episode_start_s_ = sg4::Engine::get_clock();
  next_event_ = 0;
  while (next_event_ < events_.size() && events_[next_event_].at_s <= 0.0) apply(events_[next_event_++]);
  wake_->release();
}

void FaultInjector::run() {
  for (;;) {
    if (next_event_ >= events_.size()) {
      wake_->acquire();
      continue;
    }
    // Woken early (a new episode began: the schedule changed) or on time: look again either way.
    const double at_s = episode_start_s_ + events_[next_event_].at_s;
    const double now_s = sg4::Engine::get_clock();
    if (now_s < at_s) {
      wake_->acquire_timeout(at_s - now_s);
      continue;
    }
    apply(events_[next_event_++]);
  }
}

void FaultInjector::apply(const Event& event) {
  if (event.begins) {
    switch_off(event.kind, event.node);
  } else {
    switch_on(event.kind, event.node);
  }
}

void FaultInjector::switch_off(FaultKind kind, int node) {
  switch (kind) {
    case FaultKind::node_off:
      if (off_count_[node]++ == 0) nodes_[node]->power_off();
      break;
    case FaultKind::silent:
      if (silent_count_[node]++ == 0) nodes_[node]->set_answering(false);
      break;
    case FaultKind::link_down:
      for (int link : routes_[node]) {
        if (link_down_count_[link]++ == 0) links_[link]->turn_off();
      }
      break;
  }
}

void FaultInjector::switch_on(FaultKind kind, int node) {
  switch (kind) {
    case FaultKind::node_off:
      if (--off_count_[node] == 0) nodes_[node]->power_on();
      break;
    case FaultKind::silent:
      if (--silent_count_[node] == 0) nodes_[node]->set_answering(true);
      break;
    case FaultKind::link_down:
      for (int link : routes_[node]) {
        if (--link_down_count_[link] == 0) links_[link]->turn_on();
      }
      break;
  }
}

}  // namespace uavsim
