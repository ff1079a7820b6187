#pragma once
// What the offline trainer of ddqn (train/ddqn_trainer.hpp, `uavsim train`) trains on, and how: here, in
// policy/ddqn, because ddqn's own keys ([ddqn], ddqn_policy.hpp's set_ddqn_plan) fill it in, and policy/ is
// below run/, on which the trainer runs its episodes.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/model/placement.hpp"
#include "uavsim/policy/ddqn/learner.hpp"

namespace uavsim {

/// Which network training returns: the validation's best, or the last one. The validation set is small
/// (validation_seeds layouts per size and placement), and its best can be a network that is worse on
/// held-out layouts than the later ones (docs/scaling.md, "The recipe").
enum class DdqnKeep { best, last };

/// What to train on, and how.
struct DdqnTrainingPlan {
  DdqnLearningSettings learning;  ///< the learner's hyper-parameters
  int min_nodes = 10;             ///< layouts of min_nodes .. max_nodes nodes, drawn log-uniformly
  int max_nodes = 200;            ///< the largest layouts
  Placement placement = Placement::mixed;  ///< mixed: cells or uniform, half and half
  /// The problem of a layout of `nodes` nodes drawn from `seed`, placed on cell centres (`on_cells`) or
  /// anywhere in the field: the generator's, with every other setting from the scenario.
  std::function<DecisionProblem::Config(int nodes, std::uint64_t seed, bool on_cells)> layout;
  /// More of how the model was trained, copied into the model file's training block as it is: uavsim train
  /// puts there the layouts' options of the rounds mode and the model it started from, when given.
  std::map<std::string, std::string> training_notes;
  /// The networks' starting parameters (a trained model's, to fine-tune it; learning.network must be its
  /// network); empty: initialised at random from the seed.
  std::vector<float> initial_parameters;
  long validate_every = 10000;    ///< environment steps between validations (and checkpoints)
  int validation_seeds = 2;       ///< validation layouts per size and placement
  DdqnKeep keep = DdqnKeep::best;  ///< the model returned: the lowest validation gap's network, or the last
  double time_limit_s = 0.0;      ///< wall-clock cap (0: none); cutting training short breaks determinism
  std::uint64_t seed = 1;         ///< of the networks, the layouts and the exploration
};

}  // namespace uavsim
