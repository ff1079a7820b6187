#pragma once
// A uniformly random waiting node at each decision: the floor any policy should beat.

#include "uavsim/common/rng.hpp"
#include "uavsim/policy/policy.hpp"

namespace uavsim {

/// A uniformly random waiting node; registered as "random".
class RandomPolicy final : public Policy {
 public:
  /// Draws from `rng`, which must outlive the policy.
  explicit RandomPolicy(Rng& rng) : rng_(rng) {}
  int choose(const State& state) override;

 private:
  Rng& rng_;
};

}  // namespace uavsim
