#pragma once
// ddqn: a set Q-network (uavsim/nn/set_q_network.hpp) scores every waiting node from that node's features
// and a summary of the whole state (ddqn/features.hpp), with the same weights for every node, so that one
// trained network serves any number of nodes and any layout. It picks the best-scoring waiting node
// (greedy decoding), or, while it explores, a uniformly random waiting node with probability epsilon.
//
// In a uavsim run it serves a trained model (`[ddqn] model`, the shipped one by default; `uavsim train`
// makes others) and does not learn: in the rounds mode it serves each round with the round's priorities,
// with no retraining. Under `uavsim train` the same class acts for a DdqnLearner, and hands it each step.
//
// Serving, it decides on the network's Q-values averaged over views of the state ([ddqn] symmetry): the
// state as it is and as rotated or reflected (features.hpp, "Views"). The exact Q-values are the same in
// every view, so the average is an estimate of the same values whose errors partly cancel, and it is
// exactly invariant to the views (test-time augmentation, as POMO averages over the square's eight
// symmetries, Kwon et al. 2020, but of the values, so still one greedy tour). It costs a forward pass per
// view. symmetry = none serves the network alone, as it acts while it trains.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "uavsim/common/rng.hpp"
#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/policy/ddqn/features.hpp"
#include "uavsim/policy/ddqn/learner.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// Which views of a state a served network's Q-values are averaged over ([ddqn] symmetry).
enum class DdqnSymmetry {
  none,      ///< the state alone: the network as it trained
  mirror,    ///< the state and its mirror image in the line x = y (the symmetry of the training layouts)
  dihedral,  ///< all eight symmetries of the square (DdqnFeatures::kViews)
};

/// The number of views of `symmetry`: 1, 2 or 8.
int view_count(DdqnSymmetry symmetry);

/// Deep Double Q-learning's policy on one layout; registered as "ddqn", options in [ddqn].
class DdqnPolicy final : public Policy {
 public:
  /// Serves `network` (owned) on `problem` under discount `gamma`, averaging over the views of `symmetry`;
  /// exploration draws come from `rng`, which must outlive it. `info` is what info() reports (the model,
  /// any transfer of settings).
  DdqnPolicy(const DecisionProblem& problem, std::unique_ptr<nn::SetQNetwork<float>> network, Rng& rng, double gamma,
             DdqnSymmetry symmetry = DdqnSymmetry::none, std::vector<std::pair<std::string, std::string>> info = {});
  /// Acts for `learner` on `layout` (kept alive by it), with the learner's online network, and hands it
  /// every step of the episodes in which it learns.
  DdqnPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner);

  bool learns() const override { return learner_ != nullptr; }
  void begin_episode(const EpisodeContext& context) override { epsilon_ = context.epsilon; }
  int choose(const State& state) override;
  void learn(const Transition& transition) override;
  void end_episode() override;
  std::vector<std::pair<std::string, std::string>> info() const override { return info_; }

  /// The Q-value estimates the policy decides on, Q(s, a) / c(s), for every waiting node of `state`, in
  /// index order: the network's, averaged over the views.
  std::vector<float> q_values(const State& state);

 private:
  std::shared_ptr<const DdqnLayout> layout_;  // training: the layout, shared with the replay memory
  const DdqnFeatures* features_;
  std::unique_ptr<DdqnFeatures> own_features_;  // serving: the features of the problem served
  std::unique_ptr<nn::SetQNetwork<float>> own_network_;
  nn::SetQNetwork<float>* network_;
  DdqnLearner* learner_ = nullptr;
  Rng* rng_;
  double epsilon_ = 0.0;
  std::vector<std::pair<std::string, std::string>> info_;
  int views_ = 1;
  // Scratch, reused from decision to decision.
  std::vector<int> nodes_;
  std::vector<float> node_features_;
  std::vector<float> state_features_;
  std::vector<float> view_features_;
  std::vector<float> mean_q_;

  /// The values q_values() returns, in scratch valid until the next call.
  std::span<const float> decision_values(const State& state);
};

/// Where the model shipped with uavsim is ([ddqn] model = shipped): next to an installed uavsim
/// (PREFIX/share/uavsim/models/ddqn.json), or in the source tree it was built from. Throws InputError if
/// neither exists.
std::string shipped_ddqn_model_path();

struct DdqnTrainingPlan;
class PolicyOptions;

/// uavsim train's plan from the scenario's [ddqn] section (its learning keys, each declared once with the
/// field it fills, checked when the scenario was read) and [training] gamma. Throws SettingError on a
/// combination no one key can refuse (a replay smaller than a batch).
void set_ddqn_plan(const PolicyOptions& ddqn, double gamma, DdqnTrainingPlan& plan);

/// Adds to a model file's training block the [ddqn] keys recorded under their own names, from the same
/// declarations.
void record_ddqn_plan(const DdqnTrainingPlan& plan, std::map<std::string, std::string>& record);

}  // namespace uavsim
