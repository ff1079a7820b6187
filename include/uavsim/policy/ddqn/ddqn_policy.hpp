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
//
// Searching ([ddqn] search_width = K > 1), it plans its whole tour at the first decision instead, guided by
// the network, and follows it with the mechanism ils follows its plans with (uavsim/policy/tour_follower.hpp:
// replanning after a failed visit, in each round, a fleet's shared pool, the run's time budget [ddqn]
// search_time_s). The search (ddqn_search.cpp; docs/model.md, "Searching with the network"): K rollouts of
// the greedy decoding above, each from one of the K first nodes of the highest Q-values (the first is the
// K = 1 tour), valued exactly on the tour problem with the warm start when replanning; the best of them
// polished by ils's local search and ILS iterations (uavsim/plan/ils.hpp, polish_tour). Where more than
// [ddqn] search_candidates nodes wait, the search's network scores only that many nearest the UAV.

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
#include "uavsim/policy/tour_follower.hpp"

namespace uavsim {

/// Which views of a state a served network's Q-values are averaged over ([ddqn] symmetry).
enum class DdqnSymmetry {
  none,      ///< the state alone: the network as it trained
  mirror,    ///< the state and its mirror image in the line x = y (the symmetry of the training layouts)
  dihedral,  ///< all eight symmetries of the square (DdqnFeatures::kViews)
};

/// The number of views of `symmetry`: 1, 2 or 8.
int view_count(DdqnSymmetry symmetry);

/// How a served ddqn searches ([ddqn] search_width, search_time_s): width 1 is no search.
struct DdqnSearch {
  int width = 1;              ///< K, the rollouts from different first nodes (1: greedy decoding, no plan)
  double time_s = 0.0;        ///< the run's planning budget, s (0: none; then the plans do not depend on the clock)
  /// ILS iterations of the polish after its local search (polish_tour); -1: ceil(m / 20) for a plan of m
  /// nodes (the search's own choice, not a key).
  int polish_iterations = -1;
  /// C, the candidate view ([ddqn] search_candidates; 0: none): in a search's network decisions (the first
  /// nodes' ranking and the rollouts), a state of more than C waiting nodes is scored on the rows of its C
  /// waiting nodes nearest the UAV only, their features those of the whole state. The network attends over
  /// C nodes instead of m (C^2 instead of m^2 a forward pass), as many as the shipped model trained on.
  int candidates = 60;
};

/// Deep Double Q-learning's policy on one layout; registered as "ddqn", options in [ddqn].
class DdqnPolicy final : public Policy, public FollowsTours {
 public:
  /// Serves `network` (owned) on `problem` under discount `gamma`, averaging over the views of `symmetry`;
  /// exploration draws come from `rng`, which must outlive it. `info` is what info() reports (the model,
  /// any transfer of settings).
  DdqnPolicy(const DecisionProblem& problem, std::unique_ptr<nn::SetQNetwork<float>> network, Rng& rng, double gamma,
             DdqnSymmetry symmetry = DdqnSymmetry::none, std::vector<std::pair<std::string, std::string>> info = {},
             DdqnSearch search = {});
  DdqnPolicy(const DdqnPolicy&) = delete;  // its follower calls back into it
  DdqnPolicy& operator=(const DdqnPolicy&) = delete;
  /// Acts for `learner` on `layout` (kept alive by it), with the learner's online network, and hands it
  /// every step of the episodes in which it learns.
  DdqnPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner);

  bool learns() const override { return learner_ != nullptr; }
  void begin_episode(const EpisodeContext& context) override {
    epsilon_ = context.epsilon;
    if (follower_) follower_->begin_episode();
  }
  int choose(const State& state) override;
  void learn(const Transition& transition) override;
  void observe(const Transition& transition) override {
    if (follower_) follower_->observe(transition);
  }
  void end_episode() override;
  std::vector<std::pair<std::string, std::string>> info() const override;
  TourFollower* tour_follower() override { return follower_.get(); }

  /// Searching: the planned tour from the last plan on (0-based nodes still to visit, next first); empty
  /// with search_width = 1.
  std::vector<int> remaining_tour() const { return follower_ ? follower_->remaining_tour() : std::vector<int>{}; }
  /// The nodes a search's decision in `state` scores (the candidate view: at most [ddqn] search_candidates
  /// of them, in index order), written to `nodes`, and their values, the views' mean, as the first nodes are
  /// ranked on (at width 1 too: a search's view, whatever the width).
  std::vector<float> search_values(const State& state, std::vector<int>& nodes);
  /// Searching: the discounted return the last plan expected from its start (0 with search_width = 1).
  double planned_return() const { return follower_ ? follower_->planned_return() : 0.0; }
  /// Searching: the wall time of the last plan's search, s.
  double last_plan_s() const { return last_plan_s_; }
  /// Searching: what the last plan's best rollout returned, before the polish.
  double last_rollout_return() const { return last_rollout_return_; }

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
  std::vector<int> candidate_rows_;  // the candidate view's rows kept

  DdqnSearch search_;
  std::unique_ptr<TourFollower> follower_;  // searching: plans and follows them; null at width 1
  int candidate_limit_ = 0;                 // searching: C while a plan decides; 0 outside plans (every node)
  long rollouts_ = 0;                       // searching: rollouts made, all plans together
  double last_plan_s_ = 0.0;
  double last_rollout_return_ = 0.0;

  /// The values q_values() returns, in scratch valid until the next call; with `only_view` >= 0, the
  /// network's on that view alone.
  std::span<const float> decision_values(const State& state, int only_view = -1);
  /// Keeps of nodes_ and node_features_ (every waiting node of `state`, from DdqnFeatures::compute) the rows of
  /// the candidate_limit_ waiting nodes nearest the UAV (ties to the lower index), in index order, when there
  /// are more; none are dropped outside a plan.
  void keep_candidates(const State& state);
  /// The greedy choice in `state` on decision_values(state, only_view), ties to the lowest index.
  int greedy_choice(const State& state, int only_view = -1);
  /// Searching: a tour for the request (ddqn_search.cpp).
  PlannedTour plan(const PlanRequest& request);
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
