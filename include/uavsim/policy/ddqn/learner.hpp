#pragma once
// Deep Double Q-learning (van Hasselt, Guez and Silver, AAAI 2016) of a set Q-network over the waiting
// nodes (uavsim/nn/set_q_network.hpp): experience replay, an online and a target network, and the target
// r + gamma Q_target(s', argmax_a Q_online(s', a)) (uavsim/learn/double_q_update.hpp), here with N-step
// returns and per-state value scaling:
//
//   the network learns Q~(s, a) = Q(s, a) / c(s), c(s) the state's reward scale (ddqn/features.hpp);
//   an N-step transition (s_0, a_0, r_0 .. r_{N-1}, s_N) trains on
//     y = (sum_{k<N} gamma^k r_k) / c(s_0) + gamma^N (c(s_N) / c(s_0)) Q~_target(s_N, argmax_a Q~_online(s_N, a))
//   which is the Double DQN target of Q divided by c(s_0) (0 for the bootstrap when s_N is terminal).
//
// The learner owns the networks, Adam's state, the replay memory and the schedules (epsilon, learning
// rate); a DdqnPolicy acts for it on one layout at a time and hands it every step. Replay entries keep the
// layout they came from (shared), their states, and the network's inputs for both states, computed once
// when the state is observed: an entry is drawn about batch / train_every times while it stays in the
// replay, so computing both states' features at every draw would repeat that work as often.
// One state's inputs are shared by the entry it starts and the one it ends. Past feature_cache_mb, new
// entries keep none and their features are computed when drawn: the same numbers either way.

#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/learn/double_q_update.hpp"
#include "uavsim/model/decision_problem.hpp"
#include "uavsim/nn/optim.hpp"
#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/nn/worker_pool.hpp"
#include "uavsim/policy/ddqn/features.hpp"

namespace uavsim {

/// The hyper-parameters of ddqn's learning ([ddqn] keys; defaults in the policy's registration).
struct DdqnLearningSettings {
  nn::SetQConfig network;          ///< widths and architecture (the feature sizes are set by the learner)
  long steps = 200000;             ///< environment steps of training (each a decision in a layout)
  int batch = 64;                  ///< transitions per update
  int replay_capacity = 100000;    ///< transitions kept
  int learning_starts = 2000;      ///< transitions stored before the first update
  int train_every = 1;             ///< environment steps per update
  int n_step = 3;                  ///< N of the N-step return
  int max_episode_steps = 0;       ///< training episodes end after this many steps (0: when every node is served)
  /// Fraction of the training episodes played by ils (a short plan, the validation's budget) instead of the
  /// epsilon-greedy network, their transitions stored in the replay like any other and marked as
  /// demonstrated: Deep Q-learning from Demonstrations (Hester et al. 2018), its margin loss set by `margin`.
  /// Off-policy targets make them valid transitions; they show the learner tours exploration alone rarely finds.
  double demonstrations = 0.0;
  /// l of DQfD's large-margin loss on the demonstrated transitions (0: none, demonstrations are only replayed):
  /// the demonstrated node's Q~ must lead every other's by l (Q~ is Q / c(s), learn/double_q_update.hpp).
  double margin = 0.0;
  double margin_weight = 1.0;      ///< lambda, the margin loss's weight against the TD loss
  double learning_rate = 1e-3;     ///< Adam's at the start
  double final_learning_rate = 1e-4;  ///< at the end: linear in between
  double epsilon_start = 1.0;      ///< exploration at the start
  double epsilon_end = 0.05;       ///< after epsilon_fraction of the steps
  double epsilon_fraction = 0.2;   ///< of the steps over which epsilon falls linearly
  double target_tau = 0.01;        ///< Polyak averaging of the target after each update (0: hard updates)
  int target_period = 1000;        ///< with target_tau = 0: updates between hard copies
  double huber_delta = 1.0;        ///< the loss's
  double max_gradient_norm = 10.0; ///< global gradient norm clipped to it
  int threads = 2;                 ///< worker threads of an update (the results do not depend on them)
  /// Memory for the replay's precomputed network inputs, MiB (0: none, features computed at each draw;
  /// at most kMaxFeatureCacheMb). The results do not depend on it; only the speed does.
  long feature_cache_mb = 4096;
  double gamma = 0.95;             ///< the discount (the scenario's [training] gamma)
};

/// The largest DdqnLearningSettings::feature_cache_mb: 1 PiB, far beyond any machine, and its bytes still
/// fit a long.
inline constexpr long kMaxFeatureCacheMb = 1L << 30;

/// The losses of a learner's updates, averaged over the updates of a stretch of training.
struct DdqnMeanLosses {
  double td = 0.0;      ///< the Huber loss of the TD errors (learn::UpdateStats::loss)
  double margin = 0.0;  ///< DQfD's margin loss, unweighted (learn::UpdateStats::margin_loss; 0 with no margin)
};

/// One problem the learner gathers experience on: the decision problem and its features, kept alive by
/// the replay entries that refer to it.
struct DdqnLayout {
  /// The layout of `config`, its features for discount `gamma`.
  explicit DdqnLayout(DecisionProblem::Config config, double gamma = 0.95)
      : problem(std::move(config)), features(problem, gamma) {}
  DecisionProblem problem;  ///< the problem
  DdqnFeatures features;    ///< its features
};

/// The network's inputs for one state (DdqnFeatures::compute): a row of node features per waiting node,
/// lowest index first, and the state's features.
struct DdqnStateInputs {
  std::vector<float> node_features;   ///< waiting x DdqnFeatures::kNodeFeatures
  std::vector<float> state_features;  ///< DdqnFeatures::kStateFeatures
};

/// One transition of the replay memory: an N-step transition of one layout, its return and bootstrap
/// discount already scaled by c(from).
struct DdqnReplayEntry {
  std::shared_ptr<const DdqnLayout> layout;  ///< the layout it was gathered on
  State from;      ///< s_0
  int action = 0;  ///< a_0, the node served (0-based)
  float reward = 0.0f;    ///< (sum_{k<N} gamma^k r_k) / c(s_0)
  float discount = 0.0f;  ///< gamma^N c(s_N) / c(s_0); 0 when s_N is terminal
  State to;        ///< s_N
  bool demonstrated = false;  ///< a_0 is a demonstrator's (ils's) choice
  int action_row = 0;         ///< a_0's row among from's waiting nodes
  /// The network's inputs for `from`, or null when the cache was full (computed when drawn).
  std::shared_ptr<const DdqnStateInputs> from_inputs;
  std::shared_ptr<const DdqnStateInputs> to_inputs;  ///< the same for `to`
};

/// Deep Double Q-learning with replay, N-step returns and per-state value scaling.
class DdqnLearner {
 public:
  /// A learner with networks initialised from `rng` (which it keeps: every draw of training comes from it).
  DdqnLearner(const DdqnLearningSettings& settings, Rng& rng);

  const DdqnLearningSettings& settings() const { return settings_; }  ///< as constructed, widths completed
  nn::SetQNetwork<float>& online() { return online_; }                 ///< the network being learned
  const nn::SetQNetwork<float>& online() const { return online_; }     ///< read-only
  Rng& rng() { return rng_; }                                          ///< the learner's generator
  /// Starts the online and target networks from `parameters` (a trained model's, to fine-tune it) instead of
  /// their random initialisation; Adam's moments and the replay start empty. Call before the first step.
  void start_from(std::span<const float> parameters);

  /// The exploration rate at the current step.
  double epsilon() const;
  /// The learning rate at the current step.
  double learning_rate() const;

  /// A step taken in `layout`: from `from`, node `action` earned `revenue` and led to `to`. Stores the
  /// N-step transitions it completes, and updates the network every train_every steps once enough are stored.
  /// `demonstrated`: the action is a demonstrator's (the margin loss applies to it).
  void observe(const std::shared_ptr<const DdqnLayout>& layout, const State& from, int action, double revenue,
               const State& to, bool demonstrated = false);
  /// The episode ended (its last step was observed). If it was cut short with nodes still waiting, the
  /// pending steps become shorter transitions that bootstrap on its last state (a time limit is not a
  /// terminal state).
  void end_episode();

  long steps() const { return steps_; }      ///< environment steps observed
  long updates() const { return updates_; }  ///< network updates made
  std::size_t stored() const { return replay_.size(); }  ///< transitions in the replay memory
  /// The replay memory, in storage order (a ring: once full, the oldest entries are overwritten).
  const std::vector<DdqnReplayEntry>& replay() const { return replay_; }
  /// The mean losses of the updates since the last call (NaN if none), and resets them.
  DdqnMeanLosses take_mean_losses();
  /// Bytes of network inputs the replay memory holds now (at most feature_cache_mb MiB).
  long cached_input_bytes() const { return *cached_input_bytes_; }

 private:
  struct Pending {
    State from;
    int action;
    double revenue;
    double scale;  // c(from)
    bool demonstrated;
    std::shared_ptr<const DdqnStateInputs> inputs;  // from's, or null
  };
  // The inputs of `state` in the current layout, cached if the budget allows, else null.
  std::shared_ptr<const DdqnStateInputs> inputs_of(const State& state);
  // The inputs of an entry's state (`from`, else `to`): its cached ones, or computed into scratch_.
  const DdqnStateInputs& inputs_for(const DdqnReplayEntry& entry, bool from);
  // Stores the oldest pending step's transition, bootstrapped at last_to_ (unless terminal_flush).
  void store(bool terminal_flush);
  void update();

  DdqnLearningSettings settings_;
  Rng& rng_;
  nn::SetQNetwork<float> online_;
  nn::SetQNetwork<float> target_;
  nn::Adam<float> adam_;
  nn::WorkerPool pool_;
  learn::DoubleQUpdate<float> update_;
  learn::TransitionBatch<float> batch_;

  std::shared_ptr<long> cached_input_bytes_ = std::make_shared<long>(0);  // counted down by the inputs' deleters
  std::shared_ptr<const DdqnLayout> layout_;  // of the pending steps
  std::deque<Pending> pending_;               // the current episode's last steps, not yet N-step transitions
  State last_to_;                             // the state the last observed step led to
  std::shared_ptr<const DdqnStateInputs> last_to_inputs_;  // its inputs, or null
  std::vector<DdqnReplayEntry> replay_;       // a ring of replay_capacity entries
  std::size_t replay_next_ = 0;
  long steps_ = 0;
  long updates_ = 0;
  double loss_sum_ = 0.0;         // Huber, of the updates since take_mean_losses()
  double margin_loss_sum_ = 0.0;  // the margin loss (unweighted), of the same updates
  long loss_count_ = 0;
  // Scratch of feature computation.
  std::vector<int> nodes_;
  DdqnStateInputs scratch_;
};

}  // namespace uavsim
