// The reusable UAV actor (uavsim/sim/uav.hpp) on a platform of the test's own: the observer sees every
// upload as the record has it, the one-policy start trains and evaluates, and failures come back out of
// the actor. One engine per test process (gtest_discover_tests).

#include <gtest/gtest.h>

#include <simgrid/s4u.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/radio.hpp"
#include "uavsim/policy/greedy.hpp"
#include "uavsim/policy/q_learning.hpp"
#include "uavsim/sim/platform.hpp"
#include "uavsim/sim/simulation.hpp"
#include "uavsim/sim/uav.hpp"

using namespace uavsim;
namespace sg4 = simgrid::s4u;

namespace {

/// An engine with uavsim's defaults, the built-in platform of four nodes uploading 5000 bytes each, and
/// their actors started.
struct Field {
  Field() {
    std::vector<std::string> args{"uav_test"};
    for (const std::string& a : Simulation::default_simgrid_args()) args.push_back(a);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int argc = static_cast<int>(args.size());
    engine = std::make_unique<sg4::Engine>(&argc, argv.data());
    scenario.nodes = {{{50, 0}, 1, {}}, {{50, 50}, 4, {}}, {{0, 100}, 2, {}}, {{150, 150}, 3, {}}};
    scenario.node_settings.data_bytes = 5000;
    hosts = build_field_platform(scenario);
    problem = std::make_unique<DecisionProblem>(
        problem_config(scenario, route_uplinks(hosts)));
    for (int i = 0; i < 4; ++i) {
      nodes.push_back(std::make_unique<SensorNode>(i, hosts.nodes[i], 5000, scenario.node_settings.energy));
      nodes.back()->start();
      pointers.push_back(nodes.back().get());
    }
  }

  std::unique_ptr<sg4::Engine> engine;
  Scenario scenario;
  FieldHosts hosts;
  std::unique_ptr<DecisionProblem> problem;
  std::vector<std::unique_ptr<SensorNode>> nodes;
  std::vector<SensorNode*> pointers;
};

}  // namespace

TEST(Uav, ObserverSeesEveryUploadAsRecorded) {
  Field field;
  Uav uav(field.hosts.uav, *field.problem, field.pointers);
  std::vector<Upload> uploads;
  uav.set_upload_observer([&](const Upload& u) {
    EXPECT_EQ(u.end_s, sg4::Engine::get_clock());  // called when the upload ends, in the UAV's actor
    EXPECT_EQ(sg4::this_actor::get_host(), field.hosts.uav);
    uploads.push_back(u);
  });
  GreedyPolicy greedy(*field.problem);
  PolicyRecord record;
  uav.start(greedy, TrainingSchedule{}, 0.95, record);
  field.engine->run();
  uav.check_finished();
  ASSERT_TRUE(uav.finished());

  ASSERT_EQ(uploads.size(), 4u);  // greedy does not learn: the evaluation round alone
  const Evaluation& evaluation = record.evaluation;
  for (std::size_t i = 0; i < uploads.size(); ++i) {
    const Upload& u = uploads[i];
    const LegRecord& leg = evaluation.legs[i];
    EXPECT_EQ(u.episode, 1);
    EXPECT_EQ(u.node, evaluation.order[i]);
    EXPECT_EQ(u.from_location, leg.from_location);
    EXPECT_EQ(u.visit.uploaded_bytes, 5000.0);
    EXPECT_NEAR(u.visit.hover_s, upload_time_s(5000, field.scenario.radio.rate_bps, 0.0), 1e-12);
    EXPECT_NEAR(u.visit.energy_j, leg.energy_j, 1e-9);
    EXPECT_EQ(u.visit.reported_residual_j, leg.reported_residual_j);
  }
}

TEST(Uav, OnePolicyStartTrainsThenEvaluates) {
  Field field;
  Uav uav(field.hosts.uav, *field.problem, field.pointers);
  int uploads = 0;
  int last_episode = 0;
  uav.set_upload_observer([&](const Upload& u) {
    ++uploads;
    EXPECT_GE(u.episode, last_episode);
    last_episode = u.episode;
  });
  Rng rng(7);
  QLearningPolicy learner(*field.problem, LearningParams{}, rng);
  PolicyRecord record;
  TrainingSchedule schedule;
  schedule.episodes = 50;
  schedule.epsilon = {10, 40};
  uav.start(learner, schedule, 0.95, record);
  field.engine->run();
  uav.check_finished();
  EXPECT_EQ(record.episodes.size(), 50u);
  EXPECT_EQ(record.evaluation.order.size(), 4u);
  EXPECT_EQ(uploads, 4 * 51);
  EXPECT_EQ(last_episode, 51);
}

TEST(Uav, WhatTheMissionThrowsComesBackAfterTheRun) {
  Field field;
  Uav uav(field.hosts.uav, *field.problem, field.pointers);
  uav.start([&field](World& world) {
    world.visit(field.problem->initial_state(), 2);
    throw InputError("the mission gave up");
  });
  field.engine->run();  // the actor caught it: SimGrid was not aborted
  EXPECT_FALSE(uav.finished());
  EXPECT_THROW(
      {
        try {
          uav.check_finished();
        } catch (const InputError& e) {
          EXPECT_STREQ(e.what(), "the mission gave up");
          throw;
        }
      },
      InputError);
}

TEST(Uav, AMissionThatNeverEndsIsADeadlock) {
  Field field;
  Uav uav(field.hosts.uav, *field.problem, field.pointers);
  uav.start([](World&) { sg4::Mailbox::by_name("nobody-sends-here")->get<int>(); });
  field.engine->run();
  EXPECT_THROW(uav.check_finished(), std::runtime_error);
}

TEST(Uav, ChecksItsArguments) {
  Field field;
  EXPECT_THROW(Uav(nullptr, *field.problem, field.pointers), InputError);
  std::vector<SensorNode*> three(field.pointers.begin(), field.pointers.begin() + 3);
  EXPECT_THROW(Uav(field.hosts.uav, *field.problem, three), InputError);
  std::vector<SensorNode*> with_null = field.pointers;
  with_null[1] = nullptr;
  EXPECT_THROW(Uav(field.hosts.uav, *field.problem, with_null), InputError);
  Uav uav(field.hosts.uav, *field.problem, field.pointers);
  uav.start([](World&) {});
  EXPECT_THROW(uav.start([](World&) {}), std::logic_error);
  field.engine->run();
  EXPECT_NO_THROW(uav.check_finished());
}
