// The failed step and the analytic fault model, without SimGrid: what the decision problem says a failed
// step earns, what FaultPlan::upload() predicts for each kind of outage, and the model world's episodes
// with faults.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/faults.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"

using namespace uavsim;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

DecisionProblem three_nodes(double service_time_s = 0.0, double hover_timeout_s = 60.0) {
  DecisionProblem::Config c;
  const NodeService service = NodeService::fixed(service_time_s);
  c.nodes = {{{30.0, 40.0}, 3, service}, {{30.0, 0.0}, 1, service}, {{0.0, 80.0}, 4, service}};
  c.hover_timeout_s = hover_timeout_s;
  c.uav_battery.capacity_j = 1e15;  // these tests are about timeouts, not about the UAV's battery
  return DecisionProblem(c);
}

FaultPlan plan(std::vector<Fault> faults) { return FaultPlan(std::move(faults)); }

}  // namespace

TEST(FailedStep, NoRewardButEveryPenalty) {
  const DecisionProblem p = three_nodes();
  const State s = p.initial_state();
  // Node-1 (sp 3) fails after 10 s of flight and 60 s of hover: the others (1 + 4) wait all that time.
  const double elapsed_s = 70.0;
  const double energy_j = p.energy_j(10.0, 60.0);
  EXPECT_DOUBLE_EQ(p.revenue(s, 0, elapsed_s, energy_j, ServiceEnd::failed), -7.5 * 5 * elapsed_s - 0.1 * energy_j);
  EXPECT_DOUBLE_EQ(p.revenue(s, 0, elapsed_s, energy_j, ServiceEnd::served) -
                       p.revenue(s, 0, elapsed_s, energy_j, ServiceEnd::failed),
                   30.0 * 3);
  // The node leaves the waiting set as if served: it is not visited again.
  const State next = p.next_state(s, 0);
  EXPECT_FALSE(DecisionProblem::is_waiting(next, 0));
  EXPECT_EQ(next.priority_sum, 5);
}

TEST(FailedStep, HoverTimeoutMustExceedEveryUpload) {
  EXPECT_NO_THROW(three_nodes(5.0, 5.5));
  try {
    three_nodes(5.0, 5.0);
    FAIL() << "no error";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "uav.hover_timeout_s");
    EXPECT_NE(std::string(e.what()).find("node-1's upload (5 s)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(three_nodes(0.0, 0.0), SettingError);
  EXPECT_THROW(three_nodes(0.0, -1.0), SettingError);
  EXPECT_NO_THROW(three_nodes(1e9, kInf));
}

TEST(UavBatteryReach, EveryNodeMustBeReachableAndLeftOnAFullBattery) {
  DecisionProblem::Config c;
  c.nodes = {{{300.0, 400.0}, 1, 0.0}};  // 500 m out: 100 s of flight each way at 5 m/s
  c.hover_timeout_s = 10.0;
  const double needed_j = 215.836 * 200.0 + 235.9 * 10.0;
  c.uav_battery.capacity_j = needed_j + 1.0;
  EXPECT_NO_THROW(DecisionProblem{c});
  c.uav_battery.capacity_j = needed_j - 1.0;
  try {
    DecisionProblem{c};
    FAIL() << "no error";
  } catch (const SettingError& e) {
    EXPECT_EQ(e.key(), "uav.battery_j");
    EXPECT_NE(std::string(e.what()).find("node-1 is out of reach"), std::string::npos) << e.what();
  }
}

TEST(FaultPlan, NothingFailsWithoutFaults) {
  const UploadOutcome o = FaultPlan().upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::none);
  EXPECT_DOUBLE_EQ(o.hover_s, 3.0);
  // Another node's outage does not matter.
  EXPECT_EQ(plan({{FaultKind::node_off, 1, 0.0}}).upload(0, 10.0, 3.0, 60.0).failure, ServiceFailure::none);
}

TEST(FaultPlan, NodeOff) {
  // Off during the upload [10, 13): it fails at 11.
  UploadOutcome o = plan({{FaultKind::node_off, 0, 11.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::node_off);
  EXPECT_DOUBLE_EQ(o.hover_s, 1.0);
  // Off before the UAV arrives: nobody answers, the UAV hovers until its timeout.
  o = plan({{FaultKind::node_off, 0, 5.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::timeout);
  EXPECT_DOUBLE_EQ(o.hover_s, 60.0);
  // Back on at 20, while the UAV hovers: the node uploads then.
  o = plan({{FaultKind::node_off, 0, 5.0, 20.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::none);
  EXPECT_DOUBLE_EQ(o.hover_s, 13.0);
  // Back on too late to finish before the deadline (70).
  o = plan({{FaultKind::node_off, 0, 5.0, 68.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::timeout);
  EXPECT_DOUBLE_EQ(o.hover_s, 60.0);
  // Off after the upload: no effect.
  EXPECT_EQ(plan({{FaultKind::node_off, 0, 13.5}}).upload(0, 10.0, 3.0, 60.0).failure, ServiceFailure::none);
  // Overlapping outages: on only when both are over.
  o = plan({{FaultKind::node_off, 0, 0.0, 15.0}, {FaultKind::node_off, 0, 12.0, 30.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_DOUBLE_EQ(o.hover_s, 23.0);
}

TEST(FaultPlan, LinkDown) {
  // Down when the upload starts: it fails at once.
  UploadOutcome o = plan({{FaultKind::link_down, 0, 0.0, 50.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::link_down);
  EXPECT_DOUBLE_EQ(o.hover_s, 0.0);
  // Down during it.
  o = plan({{FaultKind::link_down, 0, 12.5}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::link_down);
  EXPECT_DOUBLE_EQ(o.hover_s, 2.5);
  // Recovered before the UAV arrives.
  EXPECT_EQ(plan({{FaultKind::link_down, 0, 0.0, 9.0}}).upload(0, 10.0, 3.0, 60.0).failure, ServiceFailure::none);
  // The node starts when back on (20), and the link is down then.
  o = plan({{FaultKind::node_off, 0, 0.0, 20.0}, {FaultKind::link_down, 0, 19.0, 25.0}}).upload(0, 10.0, 3.0, 60.0);
  EXPECT_EQ(o.failure, ServiceFailure::link_down);
  EXPECT_DOUBLE_EQ(o.hover_s, 10.0);
}

TEST(FaultPlan, SilentNode) {
  UploadOutcome o = plan({{FaultKind::silent, 0, 0.0}}).upload(0, 10.0, 3.0, 7.5);
  EXPECT_EQ(o.failure, ServiceFailure::timeout);
  EXPECT_DOUBLE_EQ(o.hover_s, 7.5);
  // Answering again at 12: it uploads then.
  o = plan({{FaultKind::silent, 0, 0.0, 12.0}}).upload(0, 10.0, 3.0, 7.5);
  EXPECT_EQ(o.failure, ServiceFailure::none);
  EXPECT_DOUBLE_EQ(o.hover_s, 5.0);
  // Silent from 11, during the upload: the upload under way goes on.
  EXPECT_EQ(plan({{FaultKind::silent, 0, 11.0}}).upload(0, 10.0, 3.0, 7.5).failure, ServiceFailure::none);
  // An upload that would end after the deadline is cut there.
  o = plan({{FaultKind::silent, 0, 0.0, 15.0}}).upload(0, 10.0, 3.0, 7.5);
  EXPECT_EQ(o.failure, ServiceFailure::timeout);
  EXPECT_DOUBLE_EQ(o.hover_s, 7.5);
}

TEST(ModelWorld, FailedStepsInAnEpisode) {
  // Greedy from (0, 0) serves node-2 (30 m), node-1 (40 m), node-3. Node-1 is silent: the UAV hovers 20 s.
  const DecisionProblem p = three_nodes(0.0, 20.0);
  const FaultPlan faults = plan({{FaultKind::silent, 0, 0.0}});
  ModelWorld world(p, &faults);
  GreedyPolicy greedy(p);
  const EpisodeRunner runner(p, 0.95);
  EpisodeResult result;
  for (int episode = 0; episode < 3; ++episode) {  // every episode meets the same fault
    runner.run(greedy, world, EpisodeContext{0, 0.0, false}, true, result);
    ASSERT_EQ(result.order, (std::vector<int>{1, 0, 2}));
    EXPECT_EQ(result.totals.failures, 1);
    EXPECT_EQ(result.legs[0].failure, ServiceFailure::none);
    EXPECT_EQ(result.legs[1].failure, ServiceFailure::timeout);
    EXPECT_EQ(result.legs[2].failure, ServiceFailure::none);
    EXPECT_DOUBLE_EQ(result.legs[1].service_end_s - result.legs[1].arrive_s, 20.0);
    EXPECT_DOUBLE_EQ(result.legs[1].energy_j, p.energy_j(8.0, 20.0));
    // Node-1 failed: no reward; node-3 (sp 4) waited through the flight and the hover.
    const State after_first = p.next_state(p.initial_state(), 1);
    EXPECT_DOUBLE_EQ(result.legs[1].revenue,
                     p.revenue(after_first, 0, 28.0, p.energy_j(8.0, 20.0), ServiceEnd::failed));
    EXPECT_DOUBLE_EQ(result.legs[1].revenue, -7.5 * 4 * 28.0 - 0.1 * p.energy_j(8.0, 20.0));
    EXPECT_DOUBLE_EQ(result.legs[2].depart_s, 6.0 + 28.0);
  }
}
