#pragma once
// Several TrainingMonitors watching one training run (a progress display and a Ctrl-C handler, say):
// Simulation::run takes one monitor, so the command hands it a chain of them.

#include <string>
#include <vector>

#include "uavsim/run/training.hpp"

namespace uavsim {

/// A TrainingMonitor that tells every monitor added to it of each episode, and stops training when any
/// of them asks to.
class MonitorChain final : public TrainingMonitor {
 public:
  /// Adds `monitor` (not owned; must outlive the chain's use). Monitors are told in the order added.
  void add(TrainingMonitor& monitor) { monitors_.push_back(&monitor); }

  /// Tells each monitor, in the order added.
  void on_episode(const std::string& policy, int done, int total) override {
    for (TrainingMonitor* monitor : monitors_) monitor->on_episode(policy, done, total);
  }
  /// Any monitor may stop training.
  bool stop_requested() const override {
    for (const TrainingMonitor* monitor : monitors_) {
      if (monitor->stop_requested()) return true;
    }
    return false;
  }

 private:
  std::vector<TrainingMonitor*> monitors_;
};

}  // namespace uavsim
