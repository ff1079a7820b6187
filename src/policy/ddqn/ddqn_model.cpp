#include "uavsim/policy/ddqn/ddqn_model.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/text.hpp"
#include "uavsim/policy/ddqn/features.hpp"

namespace uavsim {

namespace {

constexpr const char* kFormat = "uavsim-ddqn-model";

std::string float_text(float value) {
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, written.ptr);
}

/// Why the network of `model` cannot be used, or "": finite parameters can still overflow float in a forward
/// pass (all of them 1e38), and a network whose Q-values are NaN or infinite would serve nodes in index
/// order. It is run on sets of 1 and 3 items whose features and state are all 0, all 1, all -1 and a mix of
/// those: the features are scaled to magnitudes of about 1 (features.hpp), so a usable network gives finite
/// values on all of them.
std::string forward_pass_overflow(const DdqnModel& model) {
  nn::SetQNetwork<float> network(model.network);
  network.set_parameters(model.parameters);
  const int f = model.network.item_features, g = model.network.global_features;
  for (const int items : {1, 3}) {
    for (const float value : {0.0f, 1.0f, -1.0f, 0.5f}) {
      nn::RowMatrix<float> x(items, f);
      nn::Vector<float> globals(g);
      for (int i = 0; i < items; ++i) {
        for (int j = 0; j < f; ++j) x(i, j) = value == 0.5f ? static_cast<float>((i + j) % 3) - 1.0f : value;
      }
      for (int j = 0; j < g; ++j) globals(j) = value == 0.5f ? static_cast<float>(j % 3) - 1.0f : value;
      for (const float q : network.q_values(x, globals)) {
        if (!std::isfinite(q)) {
          return "its network's output overflows (a Q-value of " + std::string(std::isnan(q) ? "nan" : "infinity") +
                 " on inputs of magnitude 1): its parameters are too large to use";
        }
      }
    }
  }
  return "";
}

}  // namespace

std::map<std::string, std::string> ddqn_settings_of(const DecisionProblem& problem, double gamma) {
  const RevenueWeights& w = problem.weights();
  const RotaryWingParams& r = problem.config().rotor;
  return {{"revenue.w1", shortest_text(w.w1)},
          {"revenue.w2", shortest_text(w.w2)},
          {"revenue.w3", shortest_text(w.w3)},
          {"training.gamma", shortest_text(gamma)},
          {"uav.speed_mps", shortest_text(problem.speed_mps())},
          {"uav.blade_profile_power_w", shortest_text(r.blade_profile_power_w)},
          {"uav.induced_power_w", shortest_text(r.induced_power_w)},
          {"uav.tip_speed_mps", shortest_text(r.tip_speed_mps)},
          {"uav.mean_induced_velocity_mps", shortest_text(r.mean_induced_velocity_mps)},
          {"uav.fuselage_drag_ratio", shortest_text(r.fuselage_drag_ratio)},
          {"uav.air_density_kgpm3", shortest_text(r.air_density_kgpm3)},
          {"uav.rotor_solidity", shortest_text(r.rotor_solidity)},
          {"uav.rotor_disc_area_m2", shortest_text(r.rotor_disc_area_m2)}};
}

std::vector<std::tuple<std::string, std::string, std::string>> ddqn_settings_mismatch(
    const std::map<std::string, std::string>& model, const std::map<std::string, std::string>& run) {
  std::vector<std::tuple<std::string, std::string, std::string>> out;
  for (const auto& [key, value] : run) {
    auto it = model.find(key);
    const std::string saved = it == model.end() ? "(not recorded)" : it->second;
    if (saved != value) out.emplace_back(key, saved, value);
  }
  return out;
}

std::string ddqn_model_text(const DdqnModel& model) {
  std::string parameters;
  parameters.reserve(model.parameters.size() * 12);
  for (float p : model.parameters) {
    if (!parameters.empty()) parameters += ' ';
    parameters += float_text(p);
  }
  const nn::SetQConfig& n = model.network;
  const nlohmann::json file = {
      {"format", kFormat},
      {"version", kDdqnModelVersion},
      {"features",
       {{"version", DdqnFeatures::kVersion},
        {"node", DdqnFeatures::kNodeFeatures},
        {"state", DdqnFeatures::kStateFeatures},
        {"neighbours", DdqnFeatures::kNeighbours}}},
      {"network",
       {{"architecture", std::string(nn::to_string(n.architecture))},
        {"item_features", n.item_features},
        {"global_features", n.global_features},
        {"encoder_width", n.encoder_width},
        {"context_width", n.context_width},
        {"scorer_width", n.scorer_width}}},
      {"parameter_count", model.parameters.size()},
      {"settings", model.settings},
      {"training", model.training},
      {"parameters", parameters}};
  return file.dump(1) + "\n";
}

DdqnModel parse_ddqn_model(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& why) -> void { throw InputError(source + ": " + why); };
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message ends with the token it last read, which for a truncated file is the whole list of
    // parameters (63 672 characters on one line): the byte and the reason say enough.
    std::string why = e.what();
    if (const auto last = why.find("; last read"); last != std::string::npos) why.resize(last);
    if (const auto reason = why.find(": syntax error"); reason != std::string::npos) why = why.substr(reason + 2);
    fail("not a JSON file: " + why + " (at byte " + std::to_string(e.byte) + " of " + std::to_string(text.size()) +
         (e.byte >= text.size() ? ": the file is cut short)" : ")"));
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("not a JSON file: ") + e.what());
  }
  DdqnModel model;
  try {
    if (!file.is_object() || file.value("format", std::string()) != kFormat) fail("not a uavsim ddqn model file");
    const int version = file.at("version").get<int>();
    if (version != kDdqnModelVersion) {
      fail("model file version " + std::to_string(version) + "; this uavsim reads version " +
           std::to_string(kDdqnModelVersion) + " (train it again with uavsim train)");
    }
    const nlohmann::json& features = file.at("features");
    if (features.at("version").get<int>() != DdqnFeatures::kVersion ||
        features.at("node").get<int>() != DdqnFeatures::kNodeFeatures ||
        features.at("state").get<int>() != DdqnFeatures::kStateFeatures ||
        features.at("neighbours").get<int>() != DdqnFeatures::kNeighbours) {
      fail("its feature layout (version " + features.at("version").dump() + ", " + features.at("node").dump() +
           " node and " + features.at("state").dump() + " state features) is not this uavsim's (version " +
           std::to_string(DdqnFeatures::kVersion) + ", " + std::to_string(DdqnFeatures::kNodeFeatures) + " and " +
           std::to_string(DdqnFeatures::kStateFeatures) + ")");
    }
    const nlohmann::json& network = file.at("network");
    nn::SetQConfig& n = model.network;
    try {
      n.architecture = nn::architecture_from_string(network.at("architecture").get<std::string>());
      n.item_features = network.at("item_features").get<int>();
      n.global_features = network.at("global_features").get<int>();
      n.encoder_width = network.at("encoder_width").get<int>();
      n.context_width = network.at("context_width").get<int>();
      n.scorer_width = network.at("scorer_width").get<int>();
      n.validate();
    } catch (const InputError& e) {
      fail(std::string("its network: ") + e.what());
    }
    if (n.item_features != DdqnFeatures::kNodeFeatures || n.global_features != DdqnFeatures::kStateFeatures) {
      fail("its network reads " + std::to_string(n.item_features) + " node and " + std::to_string(n.global_features) +
           " state features, not the feature layout's");
    }
    model.settings = file.at("settings").get<std::map<std::string, std::string>>();
    model.training = file.at("training").get<std::map<std::string, std::string>>();
    const std::string parameters = file.at("parameters").get<std::string>();
    const char* at = parameters.data();
    const char* end = at + parameters.size();
    while (at < end) {
      while (at < end && *at == ' ') ++at;
      if (at == end) break;
      float value = 0.0f;
      const auto [next, ec] = std::from_chars(at, end, value);
      if (ec != std::errc() || !std::isfinite(value)) fail("parameter " + std::to_string(model.parameters.size()) + " is not a finite number");
      model.parameters.push_back(value);
      at = next;
    }
    const std::size_t expected = nn::parameter_count(n);
    if (model.parameters.size() != expected) {
      fail("it holds " + std::to_string(model.parameters.size()) + " parameters; its network has " +
           std::to_string(expected));
    }
    if (const std::string overflow = forward_pass_overflow(model); !overflow.empty()) fail(overflow);
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("a field is missing or of the wrong type: ") + e.what());
  }
  return model;
}

std::string read_ddqn_model_text(const std::string& path, const std::string& source) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(source + ": is a directory, not a model file");
  std::ifstream in(path);
  if (!in) throw InputError(source + ": cannot read the model file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

DdqnModel read_ddqn_model(const std::string& path) { return parse_ddqn_model(read_ddqn_model_text(path, path), path); }

}  // namespace uavsim
