#include "uavsim/policy/ddqn/ddqn_policy.hpp"

#include <filesystem>
#include <system_error>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/policy/ddqn/trainer.hpp"
#include "uavsim/policy/registry.hpp"

namespace uavsim {

int view_count(DdqnSymmetry symmetry) {
  switch (symmetry) {
    case DdqnSymmetry::none: return 1;
    case DdqnSymmetry::mirror: return 2;  // views 0 and 1: x and y swapped
    case DdqnSymmetry::dihedral: return DdqnFeatures::kViews;
  }
  return 1;
}

DdqnPolicy::DdqnPolicy(const DecisionProblem& problem, std::unique_ptr<nn::SetQNetwork<float>> network, Rng& rng,
                       double gamma, DdqnSymmetry symmetry, std::vector<std::pair<std::string, std::string>> info)
    : own_features_(std::make_unique<DdqnFeatures>(problem, gamma)), own_network_(std::move(network)),
      network_(own_network_.get()), rng_(&rng), info_(std::move(info)), views_(view_count(symmetry)) {
  features_ = own_features_.get();
  if (network_ == nullptr) throw InputError("ddqn: no network to serve");
}

DdqnPolicy::DdqnPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner)
    : layout_(std::move(layout)), features_(&layout_->features), network_(&learner.online()), learner_(&learner),
      rng_(&learner.rng()) {}

std::span<const float> DdqnPolicy::decision_values(const State& state) {
  features_->compute(state, nodes_, node_features_, state_features_);
  const nn::VectorRef<float> globals(
      Eigen::Map<const nn::Vector<float>>(state_features_.data(), DdqnFeatures::kStateFeatures));
  const auto items = [&](const std::vector<float>& rows) {
    return nn::ItemsRef<float>(Eigen::Map<const nn::RowMatrix<float>>(rows.data(), static_cast<long>(nodes_.size()),
                                                                      DdqnFeatures::kNodeFeatures));
  };
  if (views_ == 1) return network_->q_values(items(node_features_), globals);
  mean_q_.assign(nodes_.size(), 0.0f);
  for (int view = 0; view < views_; ++view) {
    view_features_ = node_features_;
    DdqnFeatures::to_view(view, view_features_);
    const std::span<const float> q = network_->q_values(items(view_features_), globals);
    for (std::size_t i = 0; i < q.size(); ++i) mean_q_[i] += q[i];
  }
  for (float& q : mean_q_) q /= static_cast<float>(views_);
  return mean_q_;
}

int DdqnPolicy::choose(const State& state) {
  if (epsilon_ > 0.0 && rng_->uniform01() < epsilon_) return random_waiting_node(state, *rng_);
  const std::span<const float> q = decision_values(state);
  std::size_t best = 0;
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i] > q[best]) best = i;  // ties to the lowest index
  }
  return nodes_[best];
}

std::vector<float> DdqnPolicy::q_values(const State& state) {
  const std::span<const float> q = decision_values(state);
  return {q.begin(), q.end()};
}

void DdqnPolicy::learn(const Transition& t) {
  if (learner_ != nullptr) learner_->observe(layout_, t.from, t.action, t.revenue, t.to);
}

void DdqnPolicy::end_episode() {
  if (learner_ != nullptr) learner_->end_episode();
}

std::string shipped_ddqn_model_path() {
  std::vector<std::filesystem::path> candidates;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) candidates.push_back(exe.parent_path().parent_path() / "share/uavsim/models/ddqn.json");
  candidates.emplace_back(UAVSIM_SOURCE_MODELS_DIR "/ddqn.json");
  candidates.emplace_back(UAVSIM_INSTALLED_MODELS_DIR "/ddqn.json");
  for (const std::filesystem::path& path : candidates) {
    if (std::filesystem::is_regular_file(path, error)) return path.string();
  }
  throw InputError("the shipped ddqn model is missing (looked for " + candidates.front().string() + " and " +
                   candidates.back().string() + "): train one with uavsim train and set ddqn.model");
}

namespace {

std::unique_ptr<Policy> make_ddqn(const PolicyContext& c) {
  const std::string& model_option = c.options.text("model");
  const bool transfer = c.options.choice("transfer", {"false", "true"}) == "true";
  // The names of [ddqn] symmetry, once: the choice's allowed values and their meaning come from this table.
  static const std::vector<std::pair<std::string, DdqnSymmetry>> kSymmetries{
      {"dihedral", DdqnSymmetry::dihedral}, {"mirror", DdqnSymmetry::mirror}, {"none", DdqnSymmetry::none}};
  std::vector<std::string> names;
  for (const auto& [name, value] : kSymmetries) names.push_back(name);
  const std::string symmetry_name = c.options.choice("symmetry", names);
  DdqnSymmetry symmetry = DdqnSymmetry::none;
  for (const auto& [name, value] : kSymmetries) {
    if (name == symmetry_name) symmetry = value;
  }
  std::string path;
  try {
    path = model_option == "shipped" ? shipped_ddqn_model_path() : model_option;
  } catch (const InputError& e) {
    throw SettingError("ddqn.model", model_option, e.what());
  }
  DdqnModel model;
  try {
    model = read_ddqn_model(path);
  } catch (const InputError& e) {
    throw SettingError("ddqn.model", model_option, e.what());
  }
  std::vector<std::pair<std::string, std::string>> info{{"model", path}};
  for (const auto& [key, value] : model.training) info.emplace_back("trained." + key, value);
  const auto mismatches = ddqn_settings_mismatch(model.settings, ddqn_settings_of(c.problem, c.learning.gamma));
  if (!mismatches.empty() && !transfer) {
    const auto& [key, saved, run] = mismatches.front();
    throw SettingError("ddqn.model", model_option,
                       "the model was trained with " + key + " = " + saved + ", this run has " + run +
                           " (set ddqn.transfer = true to serve it anyway)");
  }
  for (const auto& [key, saved, run] : mismatches) info.emplace_back("transfer." + key, saved + " -> " + run);
  auto network = std::make_unique<nn::SetQNetwork<float>>(model.network);
  network->set_parameters(model.parameters);
  info.emplace_back("symmetry", symmetry_name);
  return std::make_unique<DdqnPolicy>(c.problem, std::move(network), c.rng, c.learning.gamma, symmetry,
                                      std::move(info));
}

/// [ddqn]'s keys: serving (model, transfer, symmetry), then learning (read by uavsim train), their defaults from
/// DdqnLearningSettings, the one place they are set.
std::vector<PolicyOption> ddqn_options() {
  const DdqnLearningSettings d;
  const DdqnTrainingPlan plan;
  const auto integer = [](long v) { return std::to_string(v); };
  return {
      {"model", "shipped", "the model file to serve (uavsim train writes one); shipped: the model shipped with uavsim",
       true},
      {"transfer", "false",
       "true: serve a model trained under other weights, gamma, speed or rotor (summary.json lists the differences)"},
      {"symmetry", "mirror",
       "average the Q-values over the state and its mirror in x = y, the training layouts' symmetry (mirror), "
       "over its 8 rotations and reflections (dihedral), or serve the network alone (none)"},
      {"architecture", std::string(nn::to_string(d.network.architecture)),
       "uavsim train: pooled (mean and max of the node encodings) or attention (one self-attention layer first)"},
      {"encoder_width", integer(d.network.encoder_width), "uavsim train: width of the per-node encoder"},
      {"context_width", integer(d.network.context_width), "uavsim train: width of the state's context vector"},
      {"scorer_width", integer(d.network.scorer_width), "uavsim train: width of the per-node scorer's layers"},
      {"steps", integer(d.steps), "uavsim train: environment steps (decisions) of training"},
      {"batch", integer(d.batch), "uavsim train: transitions per update"},
      {"replay_capacity", integer(d.replay_capacity), "uavsim train: transitions the replay memory keeps"},
      {"learning_starts", integer(d.learning_starts), "uavsim train: transitions stored before the first update"},
      {"train_every", integer(d.train_every), "uavsim train: environment steps per update"},
      {"n_step", integer(d.n_step), "uavsim train: N of the N-step return"},
      {"max_episode_steps", integer(d.max_episode_steps),
       "uavsim train: training episodes end after this many steps, bootstrapping (0: when every node is served)"},
      {"demonstrations", shortest_text(d.demonstrations),
       "uavsim train: fraction of the training episodes played by ils, stored in the replay as demonstrations"},
      {"margin", shortest_text(d.margin),
       "uavsim train: DQfD's large margin by which a demonstrated node's scaled Q must lead (0: no margin loss)"},
      {"margin_weight", shortest_text(d.margin_weight), "uavsim train: weight of the margin loss against the TD loss"},
      {"learning_rate", shortest_text(d.learning_rate), "uavsim train: Adam's learning rate at the start"},
      {"final_learning_rate", shortest_text(d.final_learning_rate), "uavsim train: ... at the end (linear in between)"},
      {"epsilon_start", shortest_text(d.epsilon_start), "uavsim train: exploration at the start"},
      {"epsilon_end", shortest_text(d.epsilon_end), "uavsim train: exploration after epsilon_fraction of the steps"},
      {"epsilon_fraction", shortest_text(d.epsilon_fraction), "uavsim train: fraction of the steps over which epsilon falls"},
      {"target_tau", shortest_text(d.target_tau), "uavsim train: Polyak averaging of the target network (0: hard copies)"},
      {"target_period", integer(d.target_period), "uavsim train: updates between hard copies (target_tau = 0)"},
      {"huber_delta", shortest_text(d.huber_delta), "uavsim train: delta of the Huber loss"},
      {"max_gradient_norm", shortest_text(d.max_gradient_norm), "uavsim train: the global gradient norm is clipped to it"},
      {"threads", integer(d.threads), "uavsim train: threads of an update (the model does not depend on them)"},
      {"feature_cache_mb", integer(d.feature_cache_mb),
       "uavsim train: MiB for the replay's precomputed network inputs (0: none; the model does not depend on it)"},
      {"validate_every", integer(plan.validate_every), "uavsim train: environment steps between validations and checkpoints"},
      {"validation_seeds", integer(plan.validation_seeds), "uavsim train: validation layouts per size and placement"},
      {"keep", "best",
       "uavsim train: the model written: the network of the lowest validation gap (best) or the last (last)"},
  };
}

const PolicyRegistrar kDdqn{
    {"ddqn",
     "Deep Double Q-learning: a set Q-network scores each waiting node; serves a trained model (uavsim train)",
     ddqn_options(), make_ddqn}};

}  // namespace

}  // namespace uavsim
