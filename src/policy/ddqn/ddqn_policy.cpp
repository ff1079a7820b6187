#include "uavsim/policy/ddqn/ddqn_policy.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <numeric>
#include <system_error>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/action_selection.hpp"
#include "uavsim/policy/ddqn/ddqn_model.hpp"
#include "uavsim/policy/ddqn/training_plan.hpp"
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
                       double gamma, DdqnSymmetry symmetry, std::vector<std::pair<std::string, std::string>> info,
                       DdqnSearch search)
    : own_features_(std::make_unique<DdqnFeatures>(problem, gamma)), own_network_(std::move(network)),
      network_(own_network_.get()), rng_(&rng), info_(std::move(info)), views_(view_count(symmetry)),
      search_(search) {
  features_ = own_features_.get();
  if (network_ == nullptr) throw InputError("ddqn: no network to serve");
  if (search_.width > 1) {
    follower_ = std::make_unique<TourFollower>(problem, gamma, search_.time_s,
                                               [this](const PlanRequest& r) { return plan(r); });
  }
}

DdqnPolicy::DdqnPolicy(std::shared_ptr<const DdqnLayout> layout, DdqnLearner& learner)
    : layout_(std::move(layout)), features_(&layout_->features), network_(&learner.online()), learner_(&learner),
      rng_(&learner.rng()) {}

void DdqnPolicy::keep_candidates(const State& state) {
  const std::size_t limit = static_cast<std::size_t>(candidate_limit_);
  if (limit == 0 || nodes_.size() <= limit) return;
  const DecisionProblem& problem = features_->problem();
  candidate_rows_.resize(nodes_.size());
  std::iota(candidate_rows_.begin(), candidate_rows_.end(), 0);
  // nodes_ is in index order, so the lower row is the lower index.
  const auto nearer = [&](int a, int b) {
    const double da = problem.distance_m(state.location, nodes_[a]);
    const double db = problem.distance_m(state.location, nodes_[b]);
    return da < db || (da == db && a < b);
  };
  std::nth_element(candidate_rows_.begin(), candidate_rows_.begin() + static_cast<long>(limit), candidate_rows_.end(),
                   nearer);
  candidate_rows_.resize(limit);
  std::sort(candidate_rows_.begin(), candidate_rows_.end());  // back to index order: ties as without the view
  constexpr int f = DdqnFeatures::kNodeFeatures;
  for (std::size_t kept = 0; kept < limit; ++kept) {
    const auto row = static_cast<std::size_t>(candidate_rows_[kept]);
    nodes_[kept] = nodes_[row];
    std::copy_n(node_features_.begin() + static_cast<long>(row * f), f, node_features_.begin() + static_cast<long>(kept * f));
  }
  nodes_.resize(limit);
  node_features_.resize(limit * f);
}

std::span<const float> DdqnPolicy::decision_values(const State& state, int only_view) {
  features_->compute(state, nodes_, node_features_, state_features_);
  keep_candidates(state);
  const nn::VectorRef<float> globals(
      Eigen::Map<const nn::Vector<float>>(state_features_.data(), DdqnFeatures::kStateFeatures));
  const auto items = [&](const std::vector<float>& rows) {
    return nn::ItemsRef<float>(Eigen::Map<const nn::RowMatrix<float>>(rows.data(), static_cast<long>(nodes_.size()),
                                                                      DdqnFeatures::kNodeFeatures));
  };
  if (views_ == 1 || only_view == 0) return network_->q_values(items(node_features_), globals);
  if (only_view > 0) {
    view_features_ = node_features_;
    DdqnFeatures::to_view(only_view, view_features_);
    return network_->q_values(items(view_features_), globals);
  }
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
  if (follower_) return follower_->choose(state);
  return greedy_choice(state);
}

int DdqnPolicy::greedy_choice(const State& state, int only_view) {
  const std::span<const float> q = decision_values(state, only_view);
  std::size_t best = 0;
  for (std::size_t i = 1; i < q.size(); ++i) {
    if (q[i] > q[best]) best = i;  // ties to the lowest index
  }
  return nodes_[best];
}

std::vector<std::pair<std::string, std::string>> DdqnPolicy::info() const {
  if (!follower_) return info_;
  std::vector<std::pair<std::string, std::string>> out = info_;
  out.emplace_back("search_width", std::to_string(search_.width));
  out.emplace_back("plans", std::to_string(follower_->plans()));
  out.emplace_back("time_limited_plans", std::to_string(follower_->time_limited_plans()));
  out.emplace_back("rollouts", std::to_string(rollouts_));
  return out;
}

std::vector<float> DdqnPolicy::search_values(const State& state, std::vector<int>& nodes) {
  candidate_limit_ = search_.candidates;
  const std::span<const float> q = decision_values(state);
  candidate_limit_ = 0;
  nodes = nodes_;
  return {q.begin(), q.end()};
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
  const bool transfer = c.options.choice("transfer") == "true";
  const std::string& symmetry_name = c.options.choice("symmetry");
  const DdqnSymmetry symmetry = symmetry_name == "dihedral" ? DdqnSymmetry::dihedral
                                : symmetry_name == "mirror" ? DdqnSymmetry::mirror
                                                            : DdqnSymmetry::none;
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
  DdqnSearch search;
  search.width = static_cast<int>(c.options.integer("search_width"));
  search.time_s = c.options.real("search_time_s");
  search.candidates = static_cast<int>(c.options.integer("search_candidates"));
  return std::make_unique<DdqnPolicy>(c.problem, std::move(network), c.rng, c.learning.gamma, symmetry,
                                      std::move(info), search);
}

/// One key of [ddqn]: its declaration, and for a learning key the field of uavsim train's plan it fills
/// (`field` is a getter of that field, const or not), its value as text (its default, the model file's record).
struct DdqnKey {
  PolicyOption option;
  std::function<void(const PolicyOptions&, DdqnTrainingPlan&)> set{};  ///< empty: a serving key
  std::function<std::string(const DdqnTrainingPlan&)> show{};
  bool recorded = false;  ///< in the model file's training block under its own name
};

template <class Field>
DdqnKey integer_key(std::string key, std::string help, Field field, long long min, long long max,
                    bool recorded = false) {
  auto show = [field](const DdqnTrainingPlan& p) { return std::to_string(field(p)); };
  std::string default_value = show(DdqnTrainingPlan{});
  return {PolicyOption::integer(key, std::move(default_value), "uavsim train: " + help, min, max),
          [field, key](const PolicyOptions& o, DdqnTrainingPlan& p) {
            field(p) = static_cast<std::remove_reference_t<decltype(field(p))>>(o.integer(key));
          },
          show, recorded};
}

template <class Field>
DdqnKey real_key(std::string key, std::string help, Field field, Bounds bounds, bool recorded = false) {
  auto show = [field](const DdqnTrainingPlan& p) { return shortest_text(field(p)); };
  std::string default_value = show(DdqnTrainingPlan{});
  return {PolicyOption::real(key, std::move(default_value), "uavsim train: " + help, bounds),
          [field, key](const PolicyOptions& o, DdqnTrainingPlan& p) { field(p) = o.real(key); }, show, recorded};
}

/// A key naming one of `names`' values.
template <class Field, class Enum>
DdqnKey choice_key(std::string key, std::string help, Field field, std::vector<std::pair<std::string, Enum>> names) {
  auto show = [field, names](const DdqnTrainingPlan& p) {
    for (const auto& [name, value] : names) {
      if (value == field(p)) return name;
    }
    return std::string();
  };
  std::vector<std::string> listed;
  for (const auto& [name, value] : names) listed.push_back(name);
  std::string default_value = show(DdqnTrainingPlan{});
  return {PolicyOption::choice(key, std::move(default_value), "uavsim train: " + help, listed),
          [field, key, names](const PolicyOptions& o, DdqnTrainingPlan& p) {
            const std::string& chosen = o.choice(key);
            for (const auto& [name, value] : names) {
              if (name == chosen) field(p) = value;
            }
          },
          show};
}

/// [ddqn]'s keys, each declared once: serving (model, transfer, symmetry, search_width, search_time_s,
/// search_candidates), then
/// learning (read by uavsim train), their defaults from DdqnLearningSettings and DdqnTrainingPlan, the one
/// place they are set.
const std::vector<DdqnKey>& ddqn_keys() {
  static const std::vector<DdqnKey> keys = [] {
    const Bounds unit{0.0, 1.0};
    const Bounds weight{0.0, 1e3};
    const Bounds rate{1e-9, 1.0};
    const Bounds scale{1e-9, 1e9};
    std::vector<DdqnKey> t;
    PolicyOption model{"model", "shipped",
                       "the model file to serve (uavsim train writes one); shipped: the model shipped with uavsim", true};
    t.push_back({model});
    t.push_back({PolicyOption::choice(
        "transfer", "false",
        "true: serve a model trained under other weights, gamma, speed or rotor (summary.json lists the differences)",
        {"false", "true"})});
    t.push_back({PolicyOption::choice(
        "symmetry", "mirror",
        "average the Q-values over the state and its mirror in x = y, the training layouts' symmetry (mirror), "
        "over its 8 rotations and reflections (dihedral), or serve the network alone (none)",
        {"dihedral", "mirror", "none"})});
    t.push_back({PolicyOption::integer(
        "search_width", "1",
        "1: greedy decoding; K > 1: plan the tour at the first decision from K rollouts of the network, each from "
        "one of its K best first nodes, the best polished by ils's local search, and follow it",
        1, 1000000)});
    t.push_back({PolicyOption::real(
        "search_time_s", "0",
        "wall-clock budget of the run's searches, s, shared by its plans as ils.time_limit_s is (0: none); a plan "
        "makes at least one rollout, and one it cuts short depends on the machine",
        Bounds{0.0, 1e9})});
    t.push_back({PolicyOption::integer(
        "search_candidates", "60",
        "C: in a state of more than C waiting nodes, the search's network scores only the C nearest the UAV "
        "(their features those of the whole state; 60: the largest layout the shipped model trained on; 0: every "
        "node); plans of at most C nodes do not depend on it",
        0, 1000000)});
    t.push_back(choice_key("architecture",
                           "pooled (mean and max of the node encodings) or attention (one self-attention layer first)",
                           [](auto& p) -> auto& { return p.learning.network.architecture; },
                           std::vector<std::pair<std::string, nn::Architecture>>{
                               {"pooled", nn::Architecture::pooled}, {"attention", nn::Architecture::attention}}));
    t.push_back(integer_key("encoder_width", "width of the per-node encoder",
                            [](auto& p) -> auto& { return p.learning.network.encoder_width; }, 1, 4096));
    t.push_back(integer_key("context_width", "width of the state's context vector",
                            [](auto& p) -> auto& { return p.learning.network.context_width; }, 1, 4096));
    t.push_back(integer_key("scorer_width", "width of the per-node scorer's layers",
                            [](auto& p) -> auto& { return p.learning.network.scorer_width; }, 1, 4096));
    t.push_back(integer_key("steps", "environment steps (decisions) of training",
                            [](auto& p) -> auto& { return p.learning.steps; }, 1, 1000000000, true));
    t.push_back(integer_key("batch", "transitions per update", [](auto& p) -> auto& { return p.learning.batch; }, 1,
                            65536, true));
    t.push_back(integer_key("replay_capacity", "transitions the replay memory keeps",
                            [](auto& p) -> auto& { return p.learning.replay_capacity; }, 1, 100000000, true));
    t.push_back(integer_key("learning_starts", "transitions stored before the first update",
                            [](auto& p) -> auto& { return p.learning.learning_starts; }, 0, 100000000));
    t.push_back(integer_key("train_every", "environment steps per update",
                            [](auto& p) -> auto& { return p.learning.train_every; }, 1, 1000000));
    t.push_back(integer_key("n_step", "N of the N-step return", [](auto& p) -> auto& { return p.learning.n_step; }, 1,
                            1000, true));
    t.push_back(integer_key("max_episode_steps",
                            "training episodes end after this many steps, bootstrapping (0: when every node is served)",
                            [](auto& p) -> auto& { return p.learning.max_episode_steps; }, 0, 100000000, true));
    t.push_back(real_key("demonstrations",
                         "fraction of the training episodes played by ils, stored in the replay as demonstrations",
                         [](auto& p) -> auto& { return p.learning.demonstrations; }, unit, true));
    t.push_back(real_key("margin",
                         "DQfD's large margin by which a demonstrated node's scaled Q must lead (0: no margin loss)",
                         [](auto& p) -> auto& { return p.learning.margin; }, weight));
    t.push_back(real_key("margin_weight", "weight of the margin loss against the TD loss",
                         [](auto& p) -> auto& { return p.learning.margin_weight; }, weight));
    t.push_back(real_key("learning_rate", "Adam's learning rate at the start",
                         [](auto& p) -> auto& { return p.learning.learning_rate; }, rate));
    t.push_back(real_key("final_learning_rate", "... at the end (linear in between)",
                         [](auto& p) -> auto& { return p.learning.final_learning_rate; }, rate));
    t.push_back(real_key("epsilon_start", "exploration at the start",
                         [](auto& p) -> auto& { return p.learning.epsilon_start; }, unit));
    t.push_back(real_key("epsilon_end", "exploration after epsilon_fraction of the steps",
                         [](auto& p) -> auto& { return p.learning.epsilon_end; }, unit));
    t.push_back(real_key("epsilon_fraction", "fraction of the steps over which epsilon falls",
                         [](auto& p) -> auto& { return p.learning.epsilon_fraction; }, unit));
    t.push_back(real_key("target_tau", "Polyak averaging of the target network (0: hard copies)",
                         [](auto& p) -> auto& { return p.learning.target_tau; }, unit));
    t.push_back(integer_key("target_period", "updates between hard copies (target_tau = 0)",
                            [](auto& p) -> auto& { return p.learning.target_period; }, 1, 100000000));
    t.push_back(real_key("huber_delta", "delta of the Huber loss", [](auto& p) -> auto& { return p.learning.huber_delta; },
                         scale));
    t.push_back(real_key("max_gradient_norm", "the global gradient norm is clipped to it",
                         [](auto& p) -> auto& { return p.learning.max_gradient_norm; }, scale));
    t.push_back(integer_key("threads", "threads of an update (the model does not depend on them)",
                            [](auto& p) -> auto& { return p.learning.threads; }, 1, 256));
    t.push_back(integer_key("feature_cache_mb",
                            "MiB for the replay's precomputed network inputs (0: none; the model does not depend on it)",
                            [](auto& p) -> auto& { return p.learning.feature_cache_mb; }, 0, kMaxFeatureCacheMb));
    t.push_back(integer_key("validate_every", "environment steps between validations and checkpoints",
                            [](auto& p) -> auto& { return p.validate_every; }, 1, 1000000000));
    t.push_back(integer_key("validation_seeds", "validation layouts per size and placement",
                            [](auto& p) -> auto& { return p.validation_seeds; }, 1, 100));
    t.push_back(choice_key("keep", "the model written: the network of the lowest validation gap (best) or the last (last)",
                           [](auto& p) -> auto& { return p.keep; },
                           std::vector<std::pair<std::string, DdqnKeep>>{{"best", DdqnKeep::best}, {"last", DdqnKeep::last}}));
    return t;
  }();
  return keys;
}

std::vector<PolicyOption> ddqn_options() {
  std::vector<PolicyOption> options;
  for (const DdqnKey& key : ddqn_keys()) options.push_back(key.option);
  return options;
}

}  // namespace

void set_ddqn_plan(const PolicyOptions& ddqn, double gamma, DdqnTrainingPlan& plan) {
  for (const DdqnKey& key : ddqn_keys()) {
    if (key.set) key.set(ddqn, plan);
  }
  plan.learning.gamma = gamma;
  if (plan.learning.replay_capacity < plan.learning.batch) {
    throw SettingError("ddqn.replay_capacity", std::to_string(plan.learning.replay_capacity),
                       "must hold at least a batch (ddqn.batch = " + std::to_string(plan.learning.batch) + ")");
  }
}

void record_ddqn_plan(const DdqnTrainingPlan& plan, std::map<std::string, std::string>& record) {
  for (const DdqnKey& key : ddqn_keys()) {
    if (key.recorded) record[key.option.key] = key.show(plan);
  }
}

namespace {

const PolicyRegistrar kDdqn{
    {"ddqn",
     "Deep Double Q-learning: a set Q-network scores each waiting node; serves a trained model (uavsim train)",
     ddqn_options(), make_ddqn}};

}  // namespace

}  // namespace uavsim
