// uavsim._uavsim: the library's face in Python (pybind11), and nothing more. Every step, revenue,
// observation's number and output is the library's: the scenario from the command line's parser, the
// decision problem's states and legs, the episode loop's own step (take_step), the Simulation and the
// output writers of the uavsim command. The package around it (python/uavsim/__init__.py) adds the
// Gymnasium-facing wrappers and runs every SimGrid simulation in a child process of its own (SimGrid
// allows one engine per process).
//
// Threads and the GIL: a simulation's policies run inside SimGrid's actors, on contexts that SimGrid switches
// on the calling thread (raw contexts; threads in sanitizer builds). run_simulation releases the GIL while the
// engine runs, and every call into a Python policy takes it back for the call alone: with thread contexts
// the actor is another OS thread, which could never take a GIL its caller kept. A Python exception is
// caught in the UAV's actor as an error_already_set (Uav keeps it and check_finished rethrows it once the
// engine has returned), and pybind11 restores it, traceback and all, as the Python exception it was.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <unordered_map>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/output/outputs.hpp"
#include "uavsim/persistence/policy_file.hpp"
#include "uavsim/policy/plugin.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/episode.hpp"
#include "uavsim/run/model_world.hpp"
#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/command_run.hpp"
#include "uavsim/sim/simulation.hpp"
#include "uavsim/version.hpp"

namespace py = pybind11;

namespace uavsim::python {

namespace {

/// The scenario of a command line, as the uavsim command reads it; a SettingError raised later (a policy's
/// option, checked when the policy is built) is reported with where the setting came from, as the command does.
Invocation read_invocation(const std::vector<std::string>& args) { return parse_command_line(args); }

// ---- actions -----------------------------------------------------------------------------------------

/// What an action must be: an integral number, nothing that would be truncated into one.
constexpr const char* kActionKinds = "an int, a numpy integer or a 0-d integral array or tensor";

/// The type's name of `value`, for messages.
std::string type_name(py::handle value) { return py::str(py::type::handle_of(value).attr("__name__")); }

/// `value` as a node index, if it is an integral number: a Python int (not a bool), a numpy integer, or a
/// 0-d array or tensor of an integral dtype (anything with __index__ and no dimension: a float, a float
/// array or tensor, a bool or a one-element vector is refused, never truncated). nullopt otherwise, or if
/// it does not fit a long.
std::optional<long> integral_index(py::handle value) {
  if (PyLong_CheckExact(value.ptr()) == 0) {  // the common case first: a Python int
    if (PyBool_Check(value.ptr()) != 0 || PyIndex_Check(value.ptr()) == 0) return std::nullopt;
    if (py::hasattr(value, "ndim") && py::cast<long>(value.attr("ndim")) != 0) return std::nullopt;
    if (py::hasattr(value, "dtype")) {
      const std::string dtype = py::str(value.attr("dtype"));
      if (dtype == "bool" || dtype == "torch.bool") return std::nullopt;
    }
  }
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
  if (!index) {
    PyErr_Clear();
    return std::nullopt;
  }
  int overflow = 0;
  const long node = PyLong_AsLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || (node == -1 && PyErr_Occurred() != nullptr)) {
    PyErr_Clear();
    return std::nullopt;
  }
  return node;
}

/// `action` as a node index; InputError (ValueError) naming it otherwise.
long action_index(py::handle action) {
  const std::optional<long> node = integral_index(action);
  if (!node) {
    throw InputError("action " + std::string(py::repr(action)) + " (" + type_name(action) +
                     ") is not a node index: " + kActionKinds);
  }
  return *node;
}

/// The message of an action that is not a waiting node of `problem` in `state`.
std::string not_waiting(long node) {
  return "action " + std::to_string(node) +
         " is not a waiting node (nodes are 0-based; info['action_mask'] marks the waiting ones)";
}

bool is_waiting_node(const State& state, long node) {
  return node >= 0 && node < static_cast<long>(state.priority.size()) &&
         DecisionProblem::is_waiting(state, static_cast<int>(node));
}

// ---- observations ------------------------------------------------------------------------------------

/// What the environments show of a state: per node (x_m, y_m, priority, waiting), the UAV's (x_m, y_m),
/// and the mask of the nodes that may be chosen. Positions come from the problem; the rest from the state.
class Observer {
 public:
  explicit Observer(const DecisionProblem& problem) : problem_(problem), n_(problem.node_count()) {
    nodes_key_ = py::str("nodes");
    uav_key_ = py::str("uav");
    mask_key_ = py::str("action_mask");
    time_key_ = py::str("time_s");
    served_key_ = py::str("served");
  }
  int node_count() const { return n_; }

  /// Writes the node rows (n_rows >= n: padding rows are zero), the UAV's position and the mask.
  void write(const State& state, double* nodes, double* uav, bool* mask, int n_rows) const {
    for (int i = 0; i < n_; ++i) {
      const Position& p = problem_.node(i).position_m;
      const int sp = state.priority[i];
      nodes[4 * i] = p.x();
      nodes[4 * i + 1] = p.y();
      nodes[4 * i + 2] = sp;
      nodes[4 * i + 3] = sp != 0 ? 1.0 : 0.0;
      mask[i] = sp != 0;
    }
    for (int i = n_; i < n_rows; ++i) {
      for (int k = 0; k < 4; ++k) nodes[4 * i + k] = 0.0;
      mask[i] = false;
    }
    const Position& u = problem_.position_of(state.location);
    uav[0] = u.x();
    uav[1] = u.y();
  }

  /// The observation dictionary and the info dictionary (action_mask, time_s) of `state`.
  std::pair<py::dict, py::dict> observe(const State& state) const {
    py::array_t<double> nodes({n_, 4});
    py::array_t<double> uav(2);
    py::array_t<bool> mask(n_);
    write(state, nodes.mutable_data(), uav.mutable_data(), mask.mutable_data(), n_);
    py::dict obs;
    obs[nodes_key_] = std::move(nodes);
    obs[uav_key_] = std::move(uav);
    py::dict info;
    info[mask_key_] = std::move(mask);
    info[time_key_] = state.time_s;
    return {std::move(obs), std::move(info)};
  }

  const py::str& served_key() const { return served_key_; }

 private:
  const DecisionProblem& problem_;
  int n_;
  py::str nodes_key_, uav_key_, mask_key_, time_key_, served_key_;
};

// ---- the model environment ---------------------------------------------------------------------------

/// An environment steps one UAV's decisions: a fleet (fleet.uavs > 1) is refused, in either engine (run()
/// flies one).
void check_one_uav(const Scenario& scenario) {
  if (scenario.fleet.uavs > 1) {
    throw InputError("fleet.uavs = " + std::to_string(scenario.fleet.uavs) +
                     ": an environment steps one UAV's decisions (uavsim.run() flies a fleet)");
  }
}

/// Where a DecisionProblem came from (the command line it was read from) and the scenario's gamma: what
/// problem.gamma and pickling a problem need, which the problem itself does not hold. Kept for the problems
/// of the model environments and of the policy contexts, for as long as each lives.
struct ProblemSource {
  std::vector<std::string> args;  ///< empty: not known (a PolicyContext's problem): it does not pickle
  double gamma = 0.0;
};

std::unordered_map<const DecisionProblem*, ProblemSource>& problem_sources() {
  static std::unordered_map<const DecisionProblem*, ProblemSource> sources;
  return sources;
}

const ProblemSource& source_of(const DecisionProblem& problem) {
  const auto it = problem_sources().find(&problem);
  if (it == problem_sources().end()) throw InputError("this DecisionProblem's scenario is not known here");
  return it->second;
}

/// A DecisionProblem read from a command line, with its source registered while it lives (the holder of the
/// problems that unpickling makes, and the model environments').
struct OwnedProblem {
  Scenario scenario;  // a world refers to its fault plan
  DecisionProblem problem;
  explicit OwnedProblem(Invocation invocation, const std::vector<std::string>& args)
      : scenario(std::move(invocation.scenario)), problem(problem_config(scenario)) {
    problem_sources()[&problem] = {args, scenario.training.learning.gamma};
  }
  OwnedProblem(const OwnedProblem&) = delete;
  OwnedProblem& operator=(const OwnedProblem&) = delete;
  ~OwnedProblem() { problem_sources().erase(&problem); }
};

/// The model engine's scenario checks: one UAV, no SimGrid platform.
Invocation model_invocation(const std::vector<std::string>& args) {
  Invocation invocation = read_invocation(args);
  check_one_uav(invocation.scenario);
  if (!invocation.scenario.platform_file.empty()) {
    // A platform's routes give the simulation its service times; without SimGrid there are none to read.
    throw InputError("platform = '" + invocation.scenario.platform_file +
                     "': the model engine takes service times from [radio] and reads no SimGrid platform "
                     "(engine='simulation' does)");
  }
  return invocation;
}

/// Where a model environment is, as few numbers as say it exactly: the model world is deterministic, so
/// its state is the clock at the episode's start and the actions taken since (replayed to restore it:
/// the same steps, bit for bit). `started` is false before the first reset().
struct ModelSnapshot {
  bool started = false;
  double episode_start_s = 0.0;
  std::vector<int> actions;
};

/// One layout stepped in the engine-free ModelWorld: every step is the episode loop's own (take_step).
class ModelCore {
 public:
  explicit ModelCore(const std::vector<std::string>& args)
      : owned_(std::make_unique<OwnedProblem>(model_invocation(args), args)) {
    world_ = make_world();
    initial_ = problem().initial_state();
    state_ = initial_;
  }
  ModelCore(const ModelCore&) = delete;
  ModelCore& operator=(const ModelCore&) = delete;

  void reset() {
    world_->reset();
    world_->restart_clock();  // every episode from 0: its rewards repeat to the bit (Gymnasium's determinism)
    snapshot_.started = true;
    snapshot_.episode_start_s = world_->now_s();
    snapshot_.actions.clear();
    state_ = initial_;  // keeps the priority vector's storage
    done_ = DecisionProblem::is_terminal(state_);
  }

  /// Why `node` cannot be the next step (an empty string if it can).
  std::string refusal(long node) const {
    if (done_) return "the episode is over: call reset() before step()";
    if (!is_waiting_node(state_, node)) return not_waiting(node);
    return {};
  }

  /// The step to `node`; throws InputError if it is not waiting or the episode is over.
  const StepResult& step(long node) {
    if (done_ || !is_waiting_node(state_, node)) throw InputError(refusal(node));
    last_ = take_step(problem(), *world_, state_, static_cast<int>(node), next_);
    snapshot_.actions.push_back(static_cast<int>(node));
    std::swap(state_, next_);
    done_ = DecisionProblem::is_terminal(state_);
    return last_;
  }

  const ModelSnapshot& snapshot() const { return snapshot_; }

  /// Back to `snapshot` (of this environment or of one of the same scenario): a new world, its clock at
  /// the episode's start, the episode's actions replayed. InputError if they are not steps of this
  /// scenario; then nothing changes.
  void restore(const ModelSnapshot& snapshot) {
    std::unique_ptr<ModelWorld> world = make_world();
    State state = initial_, next;
    bool done = true;
    if (snapshot.started) {
      world->wait_s(snapshot.episode_start_s);  // 0 + t: the clock is exactly t
      world->reset();
      done = DecisionProblem::is_terminal(state);
      for (const int node : snapshot.actions) {
        if (done || !is_waiting_node(state, node)) {
          throw InputError("set_state(): the state's step to node " + std::to_string(node) +
                           " is not a step of this environment's scenario");
        }
        take_step(problem(), *world, state, node, next);
        swap(state, next);  // uavsim::swap(State&, State&)
        done = DecisionProblem::is_terminal(state);
      }
    } else if (!snapshot.actions.empty()) {
      throw InputError("set_state(): a state before the first reset() has no actions");
    }
    world_ = std::move(world);
    state_ = std::move(state);
    done_ = done;
    snapshot_ = snapshot;
  }

  const State& state() const { return state_; }
  bool done() const { return done_; }
  const DecisionProblem& problem() const { return owned_->problem; }
  const Scenario& scenario() const { return owned_->scenario; }
  const std::vector<std::string>& args() const { return source_of(problem()).args; }

 private:
  std::unique_ptr<ModelWorld> make_world() const {
    return std::make_unique<ModelWorld>(owned_->problem, &owned_->scenario.faults);
  }

  std::unique_ptr<OwnedProblem> owned_;
  std::unique_ptr<ModelWorld> world_;
  State initial_, state_, next_;
  StepResult last_;
  bool done_ = true;
  ModelSnapshot snapshot_;
};

/// The native half of uavsim.Env(engine="model").
class ModelEnv {
 public:
  explicit ModelEnv(const std::vector<std::string>& args) : core_(args), observer_(core_.problem()) {}

  py::tuple reset() {
    core_.reset();
    auto [obs, info] = observer_.observe(core_.state());
    return py::make_tuple(std::move(obs), std::move(info));
  }

  py::tuple step(py::handle action) {
    const StepResult& step = core_.step(action_index(action));
    auto [obs, info] = observer_.observe(core_.state());
    info[observer_.served_key()] = step.end == ServiceEnd::served;
    return py::make_tuple(std::move(obs), step.revenue, core_.done(), false, std::move(info));
  }

  ModelCore& core() { return core_; }
  const ModelCore& core() const { return core_; }

 private:
  ModelCore core_;
  Observer observer_;
};

/// The native half of uavsim.VectorEnv(engine="model"): several layouts, stepped in one call, each reset
/// in the same call as its episode ends (Gymnasium's same-step autoreset: its row then shows its next
/// episode's first observation, and info's final_obs and final_info the last one's). Every action is
/// checked before any environment steps.
class VectorModelEnv {
 public:
  explicit VectorModelEnv(const std::vector<std::vector<std::string>>& args_per_env) {
    if (args_per_env.empty()) throw InputError("VectorEnv needs at least one scenario");
    for (const auto& args : args_per_env) {
      cores_.push_back(std::make_unique<ModelCore>(args));
      observers_.push_back(std::make_unique<Observer>(cores_.back()->problem()));
      rows_ = std::max(rows_, cores_.back()->problem().node_count());
    }
    returns_.assign(cores_.size(), 0.0);
    lengths_.assign(cores_.size(), 0);
  }

  int size() const { return static_cast<int>(cores_.size()); }
  int rows() const { return rows_; }
  const ModelCore& core(int i) const { return *cores_.at(i); }

  py::tuple reset() {
    for (auto& core : cores_) core->reset();
    returns_.assign(cores_.size(), 0.0);
    lengths_.assign(cores_.size(), 0);
    Batch b = batch();
    for (int e = 0; e < size(); ++e) write(b, e);
    return py::make_tuple(b.obs(), b.info());
  }

  py::tuple step(py::handle given) {
    const py::array_t<long> actions = checked_actions(given);
    const long* a = actions.data();
    for (int e = 0; e < size(); ++e) {  // all checked before any steps: a refused step changes nothing
      const std::string refusal = cores_[e]->refusal(a[e]);
      if (!refusal.empty()) throw InputError("environment " + std::to_string(e) + ": " + refusal);
    }
    Batch b = batch();
    py::array_t<double> rewards(size());
    py::array_t<bool> terminated(size());
    py::array_t<bool> truncated(size());
    py::array_t<bool> served(size());
    std::optional<Endings> endings;
    for (int e = 0; e < size(); ++e) {
      ModelCore& core = *cores_[e];
      const StepResult& step = core.step(a[e]);
      rewards.mutable_data()[e] = step.revenue;
      served.mutable_data()[e] = step.end == ServiceEnd::served;
      returns_[e] += step.revenue;  // as the episode loop sums an episode's revenue, step by step from 0
      ++lengths_[e];
      terminated.mutable_data()[e] = core.done();
      truncated.mutable_data()[e] = false;
      if (core.done()) {
        end_episode(endings, e, step.end == ServiceEnd::served);
        core.reset();  // same-step autoreset: the row shows the next episode's start
      }
      write(b, e);
    }
    py::dict info;
    if (endings) endings->add_to(info);
    b.add_to(info);
    info["served"] = std::move(served);
    return py::make_tuple(b.obs(), std::move(rewards), std::move(terminated), std::move(truncated), std::move(info));
  }

 private:
  /// The actions as m longs: an array (or a sequence, or a tensor) of an integral dtype alone; a float,
  /// a bool or anything else is refused, never truncated.
  py::array_t<long> checked_actions(py::handle given) const {
    const std::string expected = "step(): " + std::to_string(size()) + " actions expected, one per environment";
    py::array array = py::array::ensure(given);
    if (!array) throw InputError(expected + ": got " + type_name(given));
    const char kind = array.dtype().kind();
    if (kind != 'i' && kind != 'u') {
      throw InputError("step(): actions " + std::string(py::str(array)) + " (" + std::string(py::str(array.dtype())) +
                       ") are not node indices: give integers, an int array or a list of int");
    }
    if (array.ndim() != 1 || array.shape(0) != size()) throw InputError(expected);
    return py::array_t<long, py::array::c_style | py::array::forcecast>::ensure(array);
  }

  /// Gymnasium's same-step info of the episodes that ended in a step: final_obs (an object array of the
  /// last observations), final_info (their info, batched), episode (return r and length l), each with its
  /// mask (_final_obs, ...), as gymnasium's vector environments and RecordEpisodeStatistics add them. Made
  /// in the first step that ends an episode, written through raw pointers: a step ends many at once.
  struct Endings {
    py::array final_obs, final_masks;  // dtype object, None where no episode ended
    py::array_t<double> r, time;
    py::array_t<long> l;
    py::array_t<bool> served;
    std::vector<py::array_t<bool>> masks;  // _final_obs, _final_info, _episode, _action_mask, _time_s, _served

    explicit Endings(int m) : r(m), time(m), l(m), served(m) {
      const py::object full = py::module_::import("numpy").attr("full");
      final_obs = full(m, py::none(), py::arg("dtype") = "object");
      final_masks = full(m, py::none(), py::arg("dtype") = "object");
      std::fill_n(r.mutable_data(), m, 0.0);
      std::fill_n(time.mutable_data(), m, 0.0);
      std::fill_n(l.mutable_data(), m, 0L);
      std::fill_n(served.mutable_data(), m, false);
      for (int k = 0; k < 6; ++k) {
        masks.emplace_back(m);
        std::fill_n(masks.back().mutable_data(), m, false);
      }
    }
    static void put(py::array& objects, int e, py::object value) {
      auto** slots = static_cast<PyObject**>(objects.mutable_data());
      Py_XDECREF(slots[e]);
      slots[e] = value.release().ptr();
    }
    void add(int e, py::dict obs, const py::dict& info, bool ended_served, double episode_return, long length) {
      put(final_obs, e, std::move(obs));
      put(final_masks, e, info["action_mask"]);
      time.mutable_data()[e] = info["time_s"].cast<double>();
      served.mutable_data()[e] = ended_served;
      r.mutable_data()[e] = episode_return;
      l.mutable_data()[e] = length;
      for (auto& mask : masks) mask.mutable_data()[e] = true;
    }
    void add_to(py::dict& info) const {
      py::dict final_info, episode;
      final_info["action_mask"] = final_masks;
      final_info["_action_mask"] = masks[3];
      final_info["time_s"] = time;
      final_info["_time_s"] = masks[4];
      final_info["served"] = served;
      final_info["_served"] = masks[5];
      episode["r"] = r;
      episode["l"] = l;
      info["final_obs"] = final_obs;
      info["_final_obs"] = masks[0];
      info["final_info"] = final_info;
      info["_final_info"] = masks[1];
      info["episode"] = episode;
      info["_episode"] = masks[2];
    }
  };

  void end_episode(std::optional<Endings>& endings, int e, bool served) {
    if (!endings) endings.emplace(size());
    auto [obs, last] = observers_[e]->observe(cores_[e]->state());
    endings->add(e, std::move(obs), last, served, returns_[e], lengths_[e]);
    returns_[e] = 0.0;
    lengths_[e] = 0;
  }

  struct Batch {
    py::array_t<double> nodes, uav, time;
    py::array_t<bool> mask;
    py::dict obs() const {
      py::dict d;
      d["nodes"] = nodes;
      d["uav"] = uav;
      return d;
    }
    py::dict info() const {
      py::dict d;
      add_to(d);
      return d;
    }
    void add_to(py::dict& d) const {
      d["action_mask"] = mask;
      d["time_s"] = time;
    }
  };
  Batch batch() const {
    return {py::array_t<double>({size(), rows_, 4}), py::array_t<double>({size(), 2}), py::array_t<double>(size()),
            py::array_t<bool>({size(), rows_})};
  }
  void write(Batch& b, int e) const {
    observers_[e]->write(cores_[e]->state(), b.nodes.mutable_data() + static_cast<std::ptrdiff_t>(e) * rows_ * 4,
                         b.uav.mutable_data() + 2 * e, b.mask.mutable_data() + static_cast<std::ptrdiff_t>(e) * rows_,
                         rows_);
    b.time.mutable_data()[e] = cores_[e]->state().time_s;
  }

  std::vector<std::unique_ptr<ModelCore>> cores_;
  std::vector<std::unique_ptr<Observer>> observers_;
  std::vector<double> returns_;  // the running episodes' revenue so far
  std::vector<long> lengths_;    // and their steps
  int rows_ = 0;
};

// ---- Python policies in the simulation -----------------------------------------------------------------

/// One step as a Python policy's learn() and observe() see it: copies of the states, which the policy may keep.
struct PyTransition {
  State state;       ///< before the step
  int action = 0;    ///< the node served (0-based)
  double revenue = 0.0;  ///< R of the step, eq. 5, from what the world measured
  State next_state;  ///< after it
  bool served = true;  ///< false: the node's upload failed or timed out
};

/// What a Python policy's factory is given: the problem, the learning parameters, its own options and its
/// generator (seeded from the scenario's seed and the policy's name, as every policy's is).
struct PyPolicyContext {
  std::string name;
  const DecisionProblem* problem = nullptr;
  double alpha = 0.0;
  double gamma = 0.0;
  py::dict options;
  Rng* rng = nullptr;
};

/// A Policy whose hooks are a Python object's methods (choose is required; learns, begin_episode, learn,
/// observe, end_episode and info are optional). Each call takes the GIL for itself.
class PythonPolicy final : public Policy {
 public:
  PythonPolicy(py::object object, std::string name) : object_(std::move(object)), name_(std::move(name)) {
    if (!py::hasattr(object_, "choose")) {
      throw InputError("policy '" + name_ + "': its object has no choose(state) method");
    }
    choose_ = object_.attr("choose");
    learns_ = py::hasattr(object_, "learns") && py::bool_(object_.attr("learns"));
    begin_ = hook("begin_episode");
    learn_ = hook("learn");
    observe_ = hook("observe");
    end_ = hook("end_episode");
    info_ = hook("info");
  }
  ~PythonPolicy() override {
    py::gil_scoped_acquire gil;  // the references go with the GIL held, wherever the policy is destroyed
    choose_ = begin_ = learn_ = observe_ = end_ = info_ = py::object();
    object_ = py::object();
  }

  bool learns() const override { return learns_; }

  void begin_episode(const EpisodeContext& context) override {
    if (!begin_) return;
    py::gil_scoped_acquire gil;
    begin_(context);
  }

  int choose(const State& state) override {
    py::gil_scoped_acquire gil;
    const py::object node = choose_(state);  // the state is copied: the loop reuses its storage
    const std::optional<long> index = integral_index(node);
    if (!index) {
      throw py::type_error("policy '" + name_ + "': choose() returned " + std::string(py::repr(node)) + " (" +
                           type_name(node) + "), not a node index (" + kActionKinds + ", 0-based)");
    }
    if (!is_waiting_node(state, *index)) {
      // Here, not in the episode loop, whose message is the command's (1-based, no name): Python is 0-based.
      throw InputError("policy '" + name_ + "' chose node " + std::to_string(*index) +
                       ", which is not waiting to be served (nodes are 0-based; state.waiting() lists the waiting ones)");
    }
    return static_cast<int>(*index);
  }

  void learn(const Transition& t) override { call(learn_, t); }
  void observe(const Transition& t) override { call(observe_, t); }

  void end_episode() override {
    if (!end_) return;
    py::gil_scoped_acquire gil;
    end_();
  }

  std::vector<std::pair<std::string, std::string>> info() const override {
    if (!info_) return {};
    py::gil_scoped_acquire gil;
    std::vector<std::pair<std::string, std::string>> out;
    const py::object said = info_();
    if (said.is_none()) return out;
    for (const auto& [key, value] : py::cast<py::dict>(said)) {
      out.emplace_back(py::str(key), py::str(value));
    }
    return out;
  }

 private:
  py::object hook(const char* name) const {
    return py::hasattr(object_, name) ? py::object(object_.attr(name)) : py::object();
  }
  void call(const py::object& hook, const Transition& t) {
    if (!hook) return;
    py::gil_scoped_acquire gil;
    hook(PyTransition{t.from, t.action, t.revenue, t.to, t.end == ServiceEnd::served});
  }

  py::object object_;
  std::string name_;
  py::object choose_, begin_, learn_, observe_, end_, info_;
  bool learns_ = false;
};

/// A Python policy's option (key, default, help, kind, min, max, choices) as declared by _policies.py; a
/// bound of None is none.
PolicyOption python_option(const py::tuple& option) {
  auto key = py::cast<std::string>(option[0]);
  auto default_value = py::cast<std::string>(option[1]);
  auto help = py::cast<std::string>(option[2]);
  const auto kind = py::cast<std::string>(option[3]);
  if (kind == "real") {
    const double min = option[4].is_none() ? -INFINITY : py::cast<double>(option[4]);
    const double max = option[5].is_none() ? INFINITY : py::cast<double>(option[5]);
    return PolicyOption::real(std::move(key), std::move(default_value), std::move(help), Bounds{min, max});
  }
  if (kind == "integer") {
    const long long min = option[4].is_none() ? std::numeric_limits<long long>::min() : py::cast<long long>(option[4]);
    const long long max = option[5].is_none() ? std::numeric_limits<long long>::max() : py::cast<long long>(option[5]);
    return PolicyOption::integer(std::move(key), std::move(default_value), std::move(help), min, max);
  }
  if (kind == "choice") {
    return PolicyOption::choice(std::move(key), std::move(default_value), std::move(help),
                                py::cast<std::vector<std::string>>(option[6]));
  }
  return {std::move(key), std::move(default_value), std::move(help)};
}

/// Registers the Python policies of one run in the global registry, so that the scenario's `policy` key,
/// their options' keys and the Simulation see them as any policy. Meant for the child process that runs one
/// simulation (uavsim.run, Env(engine="simulation")): the registry, like the SimGrid engine, is the process's.
void register_python_policies(const py::list& policies) {
  for (const py::handle item : policies) {
    const auto spec = py::cast<py::tuple>(item);
    auto name = py::cast<std::string>(spec[0]);
    auto summary = py::cast<std::string>(spec[1]);
    std::vector<PolicyOption> options;
    for (const py::handle o : py::cast<py::list>(spec[2])) {
      options.push_back(python_option(py::cast<py::tuple>(o)));
    }
    // Shared, so that copies of the factory (the registry moves it) never touch the reference count.
    auto factory = std::make_shared<py::object>(spec[3]);
    std::vector<std::pair<std::string, PolicyOptionKind>> keys;
    for (const PolicyOption& o : options) keys.emplace_back(o.key, o.kind);
    PolicyRegistry::global().add(
        {name, summary, options, [name, keys, factory](const PolicyContext& c) -> std::unique_ptr<Policy> {
           py::gil_scoped_acquire gil;
           PyPolicyContext context{name, &c.problem, c.learning.alpha, c.learning.gamma, py::dict(), &c.rng};
           problem_sources()[&c.problem] = ProblemSource{{}, c.learning.gamma};  // for problem.gamma
           for (const auto& [key, kind] : keys) {
             if (kind == PolicyOptionKind::real) {
               context.options[py::str(key)] = py::float_(c.options.real(key));
             } else if (kind == PolicyOptionKind::integer) {
               context.options[py::str(key)] = py::int_(c.options.integer(key));
             } else {
               context.options[py::str(key)] = c.options.text(key);
             }
           }
           return std::make_unique<PythonPolicy>((*factory)(context), name);
         }});
  }
}

/// The uavsim command's run, in this process: the command line `args`, read as the command reads it, the
/// Simulation, --policy-in and --policy-out, the outputs (--output) or nothing; returns summary.json's text
/// and the comparison table the command prints without --output. One per process (SimGrid's engine).
py::dict run_simulation(const std::vector<std::string>& args, const py::list& policies) {
  register_python_policies(policies);
  Invocation invocation = read_invocation(args);
  try {
    const RunOptions& options = invocation.options;
    if (options.help || options.version || options.list_policies) {
      throw InputError("run(): --help, --version and --policy=help are the command's, not a run's");
    }
    CommandRun run(invocation);
    {
      py::gil_scoped_release release;  // Python policies take it back for each call
      run.run();
    }
    py::dict result;
    result["summary"] = summary_json(invocation.scenario, run.recorder(), run.policy_in());
    result["table"] = comparison_table(invocation.scenario, run.recorder());
    run.write_outputs();
    return result;
  } catch (const SettingError& e) {
    throw InputError(invocation.sources.describe(e));
  }
}

// ---- pickling -----------------------------------------------------------------------------------------

/// A State as plain values (pickle's state, and what two equal states share).
py::tuple state_tuple(const State& s) {
  const py::object start = s.start_bytes ? py::cast(*s.start_bytes) : py::none();
  return py::make_tuple(s.location, s.waiting_count, s.priority_sum, s.time_s, s.key,
                        py::bytes(reinterpret_cast<const char*>(s.priority.data()), s.priority.size()), start);
}

State state_from_tuple(const py::tuple& t) {
  if (t.size() != 7) throw InputError("State: not a pickled State");
  State s;
  s.location = t[0].cast<int>();
  s.waiting_count = t[1].cast<int>();
  s.priority_sum = t[2].cast<int>();
  s.time_s = t[3].cast<double>();
  s.key = t[4].cast<std::uint64_t>();
  const std::string priority = t[5].cast<std::string>();
  s.priority.assign(priority.begin(), priority.end());
  s.waiting_mask = waiting_mask_of(s.priority);
  if (!t[6].is_none()) s.start_bytes = std::make_shared<const std::vector<double>>(t[6].cast<std::vector<double>>());
  return s;
}

/// What a problem read from a scenario must still show when its scenario is read again: its layout and
/// the numbers of eq. 5.
py::tuple problem_fingerprint(const DecisionProblem& p) {
  py::list nodes;
  for (int i = 0; i < p.node_count(); ++i) {
    const Position& at = p.node(i).position_m;
    nodes.append(py::make_tuple(at.x(), at.y(), p.node(i).priority));
  }
  const Position& start = p.position_of(0);
  return py::make_tuple(nodes, start.x(), start.y(), p.weights().w1, p.weights().w2, p.weights().w3, p.speed_mps(),
                        p.flight_power_w(), p.hover_power_w());
}

/// A problem pickles as the command line its scenario was read from (read again where it is loaded) and
/// its fingerprint, which must match then.
py::tuple problem_tuple(const DecisionProblem& p) {
  const auto it = problem_sources().find(&p);
  if (it == problem_sources().end() || it->second.args.empty()) {
    throw py::type_error("this DecisionProblem does not pickle: its scenario is not known here (a policy "
                         "context's, in the simulation's process); pickle the model environment's (Env.problem)");
  }
  return py::make_tuple(it->second.args, problem_fingerprint(p));
}

std::shared_ptr<DecisionProblem> problem_from_tuple(const py::tuple& t) {
  if (t.size() != 2) throw InputError("DecisionProblem: not a pickled DecisionProblem");
  const auto args = t[0].cast<std::vector<std::string>>();
  auto owned = std::make_shared<OwnedProblem>(model_invocation(args), args);
  if (!problem_fingerprint(owned->problem).equal(t[1])) {
    throw InputError("DecisionProblem: the scenario (" + (args.empty() ? std::string("the default") : args[0]) +
                     ") no longer gives the pickled problem: its layout or weights changed");
  }
  return {owned, &owned->problem};  // shares the owner: the scenario, and the source's registration
}

/// For scripts/bench --python: the cheapest call a bound method can be, to measure Env.step against.
struct Bare {
  long noop(long x) const { return x; }
};

}  // namespace

}  // namespace uavsim::python

PYBIND11_MODULE(_uavsim, m) {
  using namespace uavsim;
  using namespace uavsim::python;
  m.doc() = "uavsim's library in Python: scenarios, the decision problem, the model world and the simulation";
  m.attr("__version__") = kVersion;

  // Bad input is the command line's one-line message, as a ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<State>(m, "State", "A state of the decision problem (a copy: it never changes under you).")
      .def_readonly("location", &State::location, "0: the UAV's start; i + 1: over node i")
      .def_readonly("waiting_count", &State::waiting_count, "nodes still waiting")
      .def_readonly("priority_sum", &State::priority_sum, "sum of the waiting nodes' priorities")
      .def_readonly("time_s", &State::time_s, "since the start of the episode")
      .def_property_readonly(
          "priority",
          [](const State& s) { return std::vector<int>(s.priority.begin(), s.priority.end()); },
          "per node: its priority 1..4 while it waits, 0 once served (a list of int: no uint8 arithmetic)")
      .def(
          "waiting",
          [](const State& s) {
            std::vector<int> nodes;
            for_each_waiting(s, [&](int node) { nodes.push_back(node); });
            return nodes;
          },
          "the waiting nodes, 0-based, lowest first")
      .def("is_waiting", [](const State& s, int node) { return node >= 0 && node < static_cast<int>(s.priority.size()) && s.priority[node] != 0; })
      .def_property_readonly("terminal", [](const State& s) { return DecisionProblem::is_terminal(s); }, "no node waits")
      .def(py::pickle(&state_tuple, &state_from_tuple))  // and so copy.copy and copy.deepcopy
      .def("__eq__", [](const State& a, const State& b) { return state_tuple(a).equal(state_tuple(b)); })
      .def("__repr__", [](const State& s) {
        std::string p;
        for (const auto v : s.priority) {
          if (!p.empty()) p += ' ';
          p += std::to_string(v);
        }
        return "State(location=" + std::to_string(s.location) + ", priority=[" + p + "], time_s=" + std::to_string(s.time_s) + ")";
      });

  py::class_<Leg>(m, "Leg", "One leg: the flight to a node and the hover over it.")
      .def_readonly("distance_m", &Leg::distance_m)
      .def_readonly("flight_s", &Leg::flight_s)
      .def_readonly("hover_s", &Leg::hover_s)
      .def_readonly("energy_j", &Leg::energy_j)
      .def_property_readonly("duration_s", &Leg::duration_s);

  py::class_<StepOutcome>(m, "StepOutcome", "The model's prediction of one step: its leg and its revenue (eq. 5).")
      .def_readonly("leg", &StepOutcome::leg)
      .def_readonly("revenue", &StepOutcome::revenue);

  py::class_<DecisionProblem, std::shared_ptr<DecisionProblem>>(
      m, "DecisionProblem", "The decision problem of a scenario (include/uavsim/model/decision_problem.hpp).")
      .def_property_readonly("node_count", &DecisionProblem::node_count)
      .def_property_readonly("gamma", [](const DecisionProblem& p) { return source_of(p).gamma; },
                             "the scenario's discount factor ([training] gamma)")
      .def(py::pickle(&problem_tuple, &problem_from_tuple))
      .def("position_of", [](const DecisionProblem& p, int location) {
        if (location < 0 || location > p.node_count()) throw py::index_error("location out of range");
        const Position& pos = p.position_of(location);
        return py::make_tuple(pos.x(), pos.y());
      }, "where location `location` is (0: the start, i + 1: node i), (x_m, y_m)")
      .def("node_priority", [](const DecisionProblem& p, int node) {
        if (node < 0 || node >= p.node_count()) throw py::index_error("node out of range");
        return p.node(node).priority;
      }, "node `node`'s priority at the start")
      .def("distance_m", [](const DecisionProblem& p, int from_location, int node) {
        if (from_location < 0 || from_location > p.node_count() || node < 0 || node >= p.node_count()) {
          throw py::index_error("location or node out of range");
        }
        return p.distance_m(from_location, node);
      }, "the distance from location `from_location` (0: start, i + 1: node i) to node `node`")
      .def("initial_state", py::overload_cast<>(&DecisionProblem::initial_state, py::const_))
      .def("step", [](const DecisionProblem& p, const State& s, int node) {
        if (node < 0 || node >= p.node_count() || !DecisionProblem::is_waiting(s, node)) throw py::value_error("node is not waiting");
        return p.step(s, node);
      }, "the model's step to waiting node `node`: its leg and its revenue")
      .def("next_state", [](const DecisionProblem& p, const State& s, int node) {
        if (node < 0 || node >= p.node_count() || !DecisionProblem::is_waiting(s, node)) throw py::value_error("node is not waiting");
        return p.next_state(s, node);
      }, "the state after the model's step to `node`")
      .def("revenue", [](const DecisionProblem& p, const State& s, int node, double elapsed_s, double energy_j, bool served) {
        if (node < 0 || node >= p.node_count()) throw py::index_error("node out of range");
        return p.revenue(s, node, elapsed_s, energy_j, served ? ServiceEnd::served : ServiceEnd::failed);
      }, py::arg("state"), py::arg("node"), py::arg("elapsed_s"), py::arg("energy_j"), py::arg("served") = true,
         "eq. 5 for the step to `node` from `state` over `elapsed_s` and `energy_j`")
      .def_property_readonly("weights", [](const DecisionProblem& p) {
        py::dict w;
        w["w1"] = p.weights().w1;
        w["w2"] = p.weights().w2;
        w["w3"] = p.weights().w3;
        return w;
      })
      .def_property_readonly("speed_mps", &DecisionProblem::speed_mps)
      .def_property_readonly("flight_power_w", &DecisionProblem::flight_power_w)
      .def_property_readonly("hover_power_w", &DecisionProblem::hover_power_w);

  py::class_<EpisodeContext>(m, "EpisodeContext", "What a policy is told at the start of an episode.")
      .def_readonly("episode", &EpisodeContext::episode, "1-based training episode; 0 for the evaluation round")
      .def_readonly("epsilon", &EpisodeContext::epsilon, "the schedule's exploration rate")
      .def_readonly("learning", &EpisodeContext::learning, "whether learn() follows each step")
      .def_readonly("max_decisions", &EpisodeContext::max_decisions);

  py::class_<PyTransition>(m, "Transition", "One step as learn() and observe() see it.")
      .def_readonly("state", &PyTransition::state)
      .def_readonly("action", &PyTransition::action)
      .def_readonly("revenue", &PyTransition::revenue)
      .def_readonly("next_state", &PyTransition::next_state)
      .def_readonly("served", &PyTransition::served);

  py::class_<Rng>(m, "Rng", "The policy's own generator (std::mt19937_64, seeded from the scenario's seed and the policy's name).")
      .def("uniform01", &Rng::uniform01, "uniform in [0, 1)")
      .def("below", [](Rng& r, std::uint32_t n) {
        if (n == 0) throw py::value_error("below(n) needs n >= 1");
        return r.below(n);
      }, "uniform integer in [0, n)")
      .def("coin", &Rng::coin);

  py::class_<PyPolicyContext>(m, "PolicyContext", "What a Python policy's factory is given.")
      .def_readonly("name", &PyPolicyContext::name)
      .def_property_readonly("problem", [](const PyPolicyContext& c) { return c.problem; }, py::return_value_policy::reference)
      .def_readonly("alpha", &PyPolicyContext::alpha)
      .def_readonly("gamma", &PyPolicyContext::gamma)
      .def_readonly("options", &PyPolicyContext::options)
      .def_property_readonly("rng", [](const PyPolicyContext& c) { return c.rng; }, py::return_value_policy::reference);

  py::class_<ModelSnapshot>(m, "EnvState",
                            "Where a model environment is (Env.get_state()): the clock at its episode's start and "
                            "the actions since, replayed by Env.set_state(). Pickles.")
      .def_readonly("started", &ModelSnapshot::started, "false before the first reset()")
      .def_readonly("episode_start_s", &ModelSnapshot::episode_start_s, "the model world's clock at the episode's start")
      .def_readonly("actions", &ModelSnapshot::actions, "the episode's actions so far, 0-based")
      .def("__eq__", [](const ModelSnapshot& a, const ModelSnapshot& b) {
        return a.started == b.started && a.episode_start_s == b.episode_start_s && a.actions == b.actions;
      })
      .def(py::pickle([](const ModelSnapshot& s) { return py::make_tuple(s.started, s.episode_start_s, s.actions); },
                      [](const py::tuple& t) {
                        if (t.size() != 3) throw InputError("EnvState: not a pickled EnvState");
                        return ModelSnapshot{t[0].cast<bool>(), t[1].cast<double>(), t[2].cast<std::vector<int>>()};
                      }))
      .def("__repr__", [](const ModelSnapshot& s) {
        return "EnvState(started=" + std::string(s.started ? "True" : "False") + ", " +
               std::to_string(s.actions.size()) + " actions)";
      });

  py::class_<ModelEnv>(m, "ModelEnv", "uavsim.Env's native half, engine='model'.")
      .def(py::init<const std::vector<std::string>&>())
      .def("reset", &ModelEnv::reset)
      .def("step", &ModelEnv::step)
      .def("snapshot", [](const ModelEnv& e) { return e.core().snapshot(); })
      .def("restore", [](ModelEnv& e, const ModelSnapshot& s) { e.core().restore(s); })
      .def_property_readonly("args", [](const ModelEnv& e) { return e.core().args(); })
      .def_property_readonly("done", [](const ModelEnv& e) { return e.core().done(); })
      .def_property_readonly("problem", [](const ModelEnv& e) { return &e.core().problem(); }, py::return_value_policy::reference_internal)
      .def_property_readonly("state", [](const ModelEnv& e) { return e.core().state(); })
      .def_property_readonly("name", [](const ModelEnv& e) { return e.core().scenario().name; })
      .def_property_readonly("gamma", [](const ModelEnv& e) { return e.core().scenario().training.learning.gamma; });

  py::class_<VectorModelEnv>(m, "VectorModelEnv", "uavsim.VectorEnv's native half, engine='model'.")
      .def(py::init<const std::vector<std::vector<std::string>>&>())
      .def("reset", &VectorModelEnv::reset)
      .def("step", &VectorModelEnv::step)
      .def_property_readonly("size", &VectorModelEnv::size)
      .def_property_readonly("rows", &VectorModelEnv::rows)
      .def("problem", [](const VectorModelEnv& e, int i) { return &e.core(i).problem(); }, py::return_value_policy::reference_internal)
      .def("state", [](const VectorModelEnv& e, int i) { return e.core(i).state(); });

  m.def("action_index", &action_index, py::arg("action"),
        "ACTION as a node index if it is an integral number (an int, a numpy integer, a 0-d integral array or "
        "tensor); ValueError otherwise: nothing is truncated");
  m.def("observe", [](const DecisionProblem& problem, const State& state) {
    auto [obs, info] = Observer(problem).observe(state);
    return py::make_tuple(std::move(obs), std::move(info));
  }, "the environments' observation and info (action_mask, time_s) of `state`");
  m.def("check_env_scenario", [](const std::vector<std::string>& args) { check_one_uav(read_invocation(args).scenario); },
        py::arg("args"), "Refuses a scenario an environment cannot step (a fleet), as its engine would.");
  m.def("run_simulation", &run_simulation, py::arg("args"), py::arg("policies"),
        "the uavsim command's run of command line `args` with Python policies [(name, summary, options, factory)], in "
        "this process: once per process (uavsim.run calls it in a child)");
  m.def("policy_names", [] {
    std::vector<std::string> names;
    for (const PolicyInfo* info : PolicyRegistry::global().all()) names.push_back(info->name);
    return names;
  }, "the registered policies' names, sorted");
  m.def("read_scenario", [](const std::vector<std::string>& args) {
    const Invocation invocation = read_invocation(args);
    py::dict out;
    out["name"] = invocation.scenario.name;
    out["policies"] = invocation.scenario.policies;
    out["seed"] = invocation.scenario.seed;
    out["nodes"] = invocation.scenario.nodes.size();
    return out;
  }, "checks command line `args` as the command does; a few of the scenario's fields");
  m.def("load_plugin", [](const std::string& path) { load_policy_plugin(path); },
        "loads a policy plugin into the global registry, as --plugin does");
  // A scenario file's `plugin = PATH.so` lines load, as in the uavsim command.
  set_scenario_plugin_loader([](const std::string& path) { load_policy_plugin(path); });
  m.def("default_scenario_text", [] { return std::string(default_scenario_text()); });

  py::class_<Bare>(m, "_Bare").def(py::init<>()).def("noop", &Bare::noop);
}
