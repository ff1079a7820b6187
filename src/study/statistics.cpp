#include "study/statistics.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uavsim {

SampleSummary summarize(std::span<const double> values, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("confidence must be in (0, 1)");
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SampleSummary s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return {0, kNaN, kNaN, kNaN};
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.stddev = s.ci_half_width = kNaN;
    return s;
  }
  double squares = 0.0;  // two passes: no cancellation when the values are large and close together
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(squares / (s.n - 1));
  const boost::math::students_t t(s.n - 1);
  s.ci_half_width = boost::math::quantile(t, 0.5 + confidence / 2.0) * s.stddev / std::sqrt(static_cast<double>(s.n));
  return s;
}

}  // namespace uavsim
