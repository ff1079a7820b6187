#pragma once
// Where the learning policies train ([training] engine): in the simulation (the SimGrid actors, the
// default) or in the model (the decision problem's analytic legs, no SimGrid: the offline trainer). Either
// way the policies are then evaluated in the simulation. docs/performance.md says when the two give
// identical results.

#include <string_view>

namespace uavsim {

/// Where learning policies train.
enum class TrainingEngine {
  simulation,  ///< in the SimGrid actors (the default)
  model,       ///< in the ModelWorld: the decision problem alone, no SimGrid
};

/// "simulation" or "model": the value of [training] engine and of summary.json's training.engine.
constexpr std::string_view training_engine_name(TrainingEngine engine) {
  return engine == TrainingEngine::model ? "model" : "simulation";
}

}  // namespace uavsim
