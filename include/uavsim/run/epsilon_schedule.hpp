#pragma once
// The paper's exploration schedule: epsilon = 1 for the first `hold_episodes` episodes, then falling
// linearly to 0 at episode `zero_episode`, and 0 after (episodes numbered from 1; Sec. IV-A: 1 for the
// first 1000 episodes, 0 at episode 6400, 8000 in all).

namespace uavsim {

/// Epsilon over the training episodes: held at 1, then linearly down to 0.
struct EpsilonSchedule {
  int hold_episodes = 1000;  ///< episodes at epsilon = 1
  int zero_episode = 6400;   ///< the episode at which epsilon reaches 0

  /// Epsilon in the 1-based `episode`.
  double at(int episode) const {
    if (episode <= hold_episodes) return 1.0;
    if (episode >= zero_episode) return 0.0;
    return static_cast<double>(zero_episode - episode) / static_cast<double>(zero_episode - hold_episodes);
  }
};

}  // namespace uavsim
