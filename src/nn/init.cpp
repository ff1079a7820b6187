// Weight initialisation: w ~ U(-a, a) as a (2 u - 1), u = Rng::uniform01() in [0, 1).
//   He (uniform):     a = sqrt(6 / fan_in)               (He, Zhang, Ren and Sun 2015: Var w = 2 / fan_in)
//   Xavier (uniform): a = sqrt(6 / (fan_in + fan_out))   (Glorot and Bengio 2010: Var w = 2 / (in + out))

#include "uavsim/nn/init.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

// Exported, as the header declares (the library is built with hidden visibility): GCC gives a function
// template's instantiations the visibility of its definition.
#pragma GCC visibility push(default)

namespace uavsim::nn {

namespace {
template <typename Scalar>
void uniform_symmetric(std::span<Scalar> weights, double bound, Rng& rng) {
  for (Scalar& w : weights) w = static_cast<Scalar>(bound * (2.0 * rng.uniform01() - 1.0));
}
}  // namespace

template <typename Scalar>
void he_uniform(std::span<Scalar> weights, int fan_in, Rng& rng) {
  if (fan_in < 1) throw std::invalid_argument("he_uniform: fan_in = " + std::to_string(fan_in) + ", must be >= 1");
  uniform_symmetric(weights, std::sqrt(6.0 / fan_in), rng);
}

template <typename Scalar>
void xavier_uniform(std::span<Scalar> weights, int fan_in, int fan_out, Rng& rng) {
  if (fan_in < 0 || fan_out < 0 || fan_in + fan_out < 1) {
    throw std::invalid_argument("xavier_uniform: fan_in = " + std::to_string(fan_in) + ", fan_out = " +
                                std::to_string(fan_out) + ": both >= 0, their sum >= 1");
  }
  uniform_symmetric(weights, std::sqrt(6.0 / (fan_in + fan_out)), rng);
}

template void he_uniform<float>(std::span<float>, int, Rng&);
template void he_uniform<double>(std::span<double>, int, Rng&);
template void xavier_uniform<float>(std::span<float>, int, int, Rng&);
template void xavier_uniform<double>(std::span<double>, int, int, Rng&);

}  // namespace uavsim::nn

#pragma GCC visibility pop
