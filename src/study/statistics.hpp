#pragma once
// Mean and confidence interval of a sample of independent runs (one value per seed). The interval is
// Student's t: mean +- t_{(1+c)/2, n-1} * s / sqrt(n), with s the sample standard deviation; it needs
// n >= 2 (for n = 1 the half-width is NaN).

#include <span>

namespace uavsim {

struct SampleSummary {
  int n = 0;
  double mean = 0.0;
  double stddev = 0.0;           ///< sample standard deviation (n - 1 in the denominator); NaN for n < 2
  double ci_half_width = 0.0;    ///< NaN for n < 2
  double ci_low() const { return mean - ci_half_width; }
  double ci_high() const { return mean + ci_half_width; }
};

/// Summary of `values` with a `confidence` (in (0, 1)) interval. An empty sample gives n = 0, NaNs.
SampleSummary summarize(std::span<const double> values, double confidence = 0.95);

}  // namespace uavsim
