#pragma once
// Service priority from residual energy (the paper, Sec. III, after Zeng, Yao and Hu 2017: nodes with
// less residual energy are served first). Thresholds on the residual fraction f of the battery:
//
//   sp = 1 (low) if f > low_above, 2 (medium) if f > medium_above, 3 (high) if f > high_above, else 4
//
// Default: quartiles (above 75% low ... 25% and below very high).

namespace uavsim {

/// Thresholds on the residual fraction that set a node's priority.
struct PriorityThresholds {
  double low_above = 0.75;     ///< above this fraction: priority 1
  double medium_above = 0.50;  ///< above this (and not above low_above): priority 2
  double high_above = 0.25;    ///< above this: priority 3; at or below it: 4

  /// Whether 1 >= low_above > medium_above > high_above >= 0.
  bool valid() const { return 1.0 >= low_above && low_above > medium_above && medium_above > high_above && high_above >= 0.0; }

  /// The priority 1..4 of a node whose battery holds `fraction` of its capacity.
  int priority_of(double fraction) const {
    if (fraction > low_above) return 1;
    if (fraction > medium_above) return 2;
    if (fraction > high_above) return 3;
    return 4;
  }
};

}  // namespace uavsim
