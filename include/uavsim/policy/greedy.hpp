#pragma once
// The paper's baseline (Algorithm 2): fly to the nearest waiting node, ignoring priorities.

#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// Algorithm 2 of the paper; registered as "greedy".
class GreedyPolicy final : public Policy {
 public:
  /// Greedy over `problem`'s legs.
  explicit GreedyPolicy(const DecisionProblem& problem) : problem_(problem) {}
  /// The waiting node nearest the UAV; ties go to the lowest index.
  int choose(const State& state) override;

 private:
  const DecisionProblem& problem_;
};

}  // namespace uavsim
