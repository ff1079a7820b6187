#pragma once
// Weight initialisation from uavsim::Rng (its uniform01, transformed here: no std:: distribution, so the
// same seed gives the same weights with any standard library).

#include <span>

#include "uavsim/common/rng.hpp"

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// Fills `weights` with draws from U(-a, a), a = sqrt(6 / fan_in): He et al.'s initialisation (ICCV 2015)
/// in its uniform form, for a layer a ReLU follows. fan_in >= 1 (else std::invalid_argument).
template <typename Scalar>
void he_uniform(std::span<Scalar> weights, int fan_in, Rng& rng);
/// Fills `weights` with draws from U(-a, a), a = sqrt(6 / (fan_in + fan_out)): Glorot and Bengio's
/// (AISTATS 2010), for a linear layer. fan_in + fan_out >= 1 (else std::invalid_argument).
template <typename Scalar>
void xavier_uniform(std::span<Scalar> weights, int fan_in, int fan_out, Rng& rng);

extern template void he_uniform<float>(std::span<float>, int, Rng&);
extern template void he_uniform<double>(std::span<double>, int, Rng&);
extern template void xavier_uniform<float>(std::span<float>, int, int, Rng&);
extern template void xavier_uniform<double>(std::span<double>, int, int, Rng&);

}  // namespace uavsim::nn

#pragma GCC visibility pop
