// The UAV's actor: the one place where a mission is put on a host, its exceptions are kept out of
// SimGrid's scheduler, and uploads are reported. Flights and uploads themselves are SimulatedWorld's.

#include "uavsim/sim/uav.hpp"

#include <simgrid/s4u.hpp>

#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

namespace sg4 = simgrid::s4u;

namespace uavsim {

/// The SimulatedWorld, unchanged, with the observer told of each visit it completes.
class Uav::ObservedWorld final : public World {
 public:
  explicit ObservedWorld(Uav& uav) : uav_(uav) {}

  void reset() override {
    uav_.world_.reset();
    ++episode_;
  }
  double now_s() const override { return uav_.world_.now_s(); }
  Visit fly_home(int location) override { return uav_.world_.fly_home(location); }
  void wait_s(double duration_s) override { uav_.world_.wait_s(duration_s); }
  NodeReading read_node(int node) override { return uav_.world_.read_node(node); }
  void restart_channel_draws() override { uav_.world_.restart_channel_draws(); }
  Visit visit(const State& state, int node) override {
    Visit v = uav_.world_.visit(state, node);
    if (uav_.observer_ && v.failure == ServiceFailure::none) {
      uav_.observer_(Upload{node, state.location, episode_, uav_.world_.now_s(), v});
    }
    return v;
  }

 private:
  Uav& uav_;
  int episode_ = 0;
};

Uav::Uav(sg4::Host* host, const DecisionProblem& problem, std::vector<SensorNode*> nodes, FaultInjector* faults)
    : host_(host), problem_(problem), world_(problem, nodes, faults), observed_(std::make_unique<ObservedWorld>(*this)) {
  if (host == nullptr) throw InputError("the UAV needs a host");
  if (static_cast<int>(nodes.size()) != problem.node_count()) {
    throw InputError("the UAV was given " + std::to_string(nodes.size()) + " sensor nodes for a problem of " +
                     std::to_string(problem.node_count()));
  }
  for (const SensorNode* node : nodes) {
    if (node == nullptr) throw InputError("the UAV was given a null sensor node");
  }
}

Uav::~Uav() = default;

void Uav::start(Mission mission) {
  if (started_) throw std::logic_error("Uav::start called twice");
  started_ = true;
  sg4::Actor::create("uav", host_, [this, mission = std::move(mission)] {
    try {
      mission(*observed_);
      finished_ = true;
    } catch (const simgrid::ForcefulKillException&) {
      throw;  // SimGrid unwinding the actor (a deadlock, its host off): an actor must never survive it
    } catch (...) {
      failure_ = std::current_exception();
    }
  });
}

void Uav::start(Policy& policy, const TrainingSchedule& schedule, double gamma, PolicyRecord& record,
                TrainingMonitor* monitor) {
  start([&problem = problem_, &policy, schedule, gamma, &record, monitor](World& world) {
    train_and_evaluate(problem, gamma, schedule, policy, world, record, monitor);
  });
}

void Uav::check_finished() const {
  if (failure_) std::rethrow_exception(failure_);
  if (!finished_) throw std::runtime_error("the simulation ended before the UAV finished its mission (deadlock)");
}

}  // namespace uavsim
