// SIGINT and SIGTERM in a whole simulation: the run stops after the current episode, keeps what completed,
// and says so. The signal is raised from inside the run (after a chosen episode), so that the test is
// deterministic; tests/cli_test.sh sends real signals to the command.

#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include "interrupt.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

using namespace uavsim;

namespace {

/// Raises `signal` after training episode `at` of `policy`, and otherwise leaves the decision to stop to
/// the InterruptMonitor: the way a progress display composes with it.
class RaiseAfter final : public TrainingMonitor {
 public:
  RaiseAfter(const TrainingMonitor& inner, std::string policy, int at, int signal)
      : inner_(inner), policy_(std::move(policy)), at_(at), signal_(signal) {}
  void on_episode(const std::string& policy, int done, int) override {
    ++episodes_;
    if (policy == policy_ && done == at_) std::raise(signal_);
  }
  bool stop_requested() const override { return inner_.stop_requested(); }
  int episodes_ = 0;

 private:
  const TrainingMonitor& inner_;
  std::string policy_;
  int at_;
  int signal_;
};

Scenario scenario(const std::string& policies) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  return read_scenario(file, "paper-scenario1.ini", {"policy=" + policies, "training.episodes=500"});
}

}  // namespace

TEST(Interrupt, SigintStopsAfterTheCurrentEpisode) {
  const Scenario s = scenario("greedy,double-q,q-learning");
  Simulation simulation(s, {});
  InterruptMonitor interrupt;  // after the engine, whose own SIGINT handler would exit
  RaiseAfter monitor(interrupt, "double-q", 123, SIGINT);
  const Recorder recorder = simulation.run(&monitor);

  EXPECT_EQ(InterruptMonitor::received(), SIGINT);
  EXPECT_EQ(InterruptMonitor::exit_status(), 130);
  const auto& runs = recorder.policies();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_FALSE(runs[0].interrupted);  // greedy: evaluated before the signal
  EXPECT_EQ(runs[0].evaluation.order.size(), 6u);
  EXPECT_TRUE(runs[1].interrupted);
  EXPECT_EQ(runs[1].episodes.size(), 123u);  // every completed episode, none after
  EXPECT_TRUE(runs[1].evaluation.order.empty());
  EXPECT_TRUE(runs[2].interrupted);  // never started
  EXPECT_TRUE(runs[2].episodes.empty());
  EXPECT_EQ(monitor.episodes_, 123);
}

TEST(Interrupt, SigtermToo) {
  const Scenario s = scenario("double-q");
  Simulation simulation(s, {});
  InterruptMonitor interrupt;
  RaiseAfter monitor(interrupt, "double-q", 7, SIGTERM);
  const Recorder recorder = simulation.run(&monitor);
  EXPECT_EQ(InterruptMonitor::exit_status(), 143);
  EXPECT_EQ(recorder.policies()[0].episodes.size(), 7u);
}

TEST(Interrupt, NoSignalNoStop) {
  const Scenario s = scenario("double-q");
  Simulation simulation(s, {});
  InterruptMonitor interrupt;
  const Recorder recorder = simulation.run(&interrupt);
  EXPECT_EQ(InterruptMonitor::exit_status(), 0);
  EXPECT_FALSE(recorder.policies()[0].interrupted);
  EXPECT_EQ(recorder.policies()[0].episodes.size(), 500u);
}
