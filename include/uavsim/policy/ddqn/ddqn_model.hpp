#pragma once
// A ddqn model file: a trained set Q-network (uavsim/nn/set_q_network.hpp), the feature layout it reads
// (ddqn/features.hpp), the settings that give its Q-values their meaning, and how it was trained. JSON,
// versioned:
//
//   {"format": "uavsim-ddqn-model", "version": 1,
//    "features": {"version": 1, "node": 12, "state": 6, "neighbours": 16},
//    "network": {"architecture": "pooled", "item_features": 12, "global_features": 6, "encoder_width": 64,
//                "context_width": 64, "scorer_width": 64},
//    "parameters": "0.0123 -0.25 ...",            (every parameter, float shortest text, blocks in order)
//    "settings": {"revenue.w1": "30", ...},       (ddqn_settings_of: what the Q-values mean)
//    "training": {"nodes": "10-200", ...}}        (how it was trained: reported, never checked)
//
// Loading checks the format, the version, the feature layout and the network against this build, and a
// run's settings against the model's: a mismatch is refused in one line naming the key, unless the run asks
// for the transfer explicitly ([ddqn] transfer = true), which summary.json then records.

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "uavsim/model/decision_problem.hpp"
#include "uavsim/nn/set_q_network.hpp"

namespace uavsim {

/// What a model file holds.
struct DdqnModel {
  nn::SetQConfig network;          ///< the network's hyper-parameters
  std::vector<float> parameters;   ///< its flat parameter vector
  std::map<std::string, std::string> settings;  ///< scenario key -> value as text (ddqn_settings_of)
  std::map<std::string, std::string> training;  ///< how it was trained: name -> value as text
};

/// The version of the model file format this build reads and writes.
inline constexpr int kDdqnModelVersion = 1;

/// The settings that give a ddqn's Q-values their meaning, for a problem and a discount: the weights of
/// eq. 5, gamma, the speed and every rotor parameter of P(V), by their scenario keys, as shortest text.
std::map<std::string, std::string> ddqn_settings_of(const DecisionProblem& problem, double gamma);

/// The keys of `run` whose values differ from the model's: (key, the model's value, the run's).
std::vector<std::tuple<std::string, std::string, std::string>> ddqn_settings_mismatch(
    const std::map<std::string, std::string>& model, const std::map<std::string, std::string>& run);

/// The model as the text of its file.
std::string ddqn_model_text(const DdqnModel& model);

/// The model in `text` (named `source` in errors), checked against this build's feature layout and
/// network. Throws InputError "SOURCE: what is wrong".
DdqnModel parse_ddqn_model(const std::string& text, const std::string& source);

/// The text of the model file `path`; throws InputError naming `source` if it is a directory or cannot be read.
std::string read_ddqn_model_text(const std::string& path, const std::string& source);

/// The model in the file `path`; throws InputError naming the file if it cannot be read or is not one.
DdqnModel read_ddqn_model(const std::string& path);

}  // namespace uavsim
