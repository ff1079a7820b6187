// The Huber loss, Adam and global gradient-norm clipping.
//
//   Huber_delta(x) = x^2 / 2                  if |x| <= delta
//                  = delta (|x| - delta / 2)  otherwise;    dHuber/dx = clamp(x, -delta, delta)
//
//   Adam (Kingma and Ba 2015, Algorithm 1), at step t = 1, 2, ... with gradient g:
//     m <- beta1 m + (1 - beta1) g,    v <- beta2 v + (1 - beta2) g^2
//     theta <- theta - alpha (m / (1 - beta1^t)) / (sqrt(v / (1 - beta2^t)) + eps)
//
//   Clipping (Pascanu et al. 2013): ||g|| = sqrt(sum_i g_i^2); if ||g|| > max_norm, g <- g max_norm / ||g||.

#include "uavsim/nn/optim.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "uavsim/common/errors.hpp"

// Exported, as the header declares (the library is built with hidden visibility): GCC gives a function
// template's instantiations the visibility of its definition.
#pragma GCC visibility push(default)

namespace uavsim::nn {

template <typename Scalar>
Scalar huber(Scalar x, Scalar delta) {
  const Scalar a = std::abs(x);
  return a <= delta ? Scalar(0.5) * x * x : delta * (a - Scalar(0.5) * delta);
}

template <typename Scalar>
Scalar huber_gradient(Scalar x, Scalar delta) {
  return x > delta ? delta : (x < -delta ? -delta : x);
}

void AdamConfig::validate() const {
  auto fail = [](const char* key, double value, const char* range) {
    throw InputError(std::string("adam.") + key + " = " + std::to_string(value) + ": must be " + range);
  };
  if (!(learning_rate > 0.0) || !std::isfinite(learning_rate)) fail("learning_rate", learning_rate, "> 0");
  if (!(beta1 >= 0.0 && beta1 < 1.0)) fail("beta1", beta1, "in [0, 1)");
  if (!(beta2 >= 0.0 && beta2 < 1.0)) fail("beta2", beta2, "in [0, 1)");
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) fail("epsilon", epsilon, "> 0");
}

template <typename Scalar>
Adam<Scalar>::Adam(std::size_t parameter_count, const AdamConfig& config)
    : config_(config), m_(parameter_count, Scalar(0)), v_(parameter_count, Scalar(0)) {
  config_.validate();
}

template <typename Scalar>
void Adam<Scalar>::step(std::span<Scalar> parameters, std::span<const Scalar> gradient) {
  if (parameters.size() != m_.size() || gradient.size() != m_.size()) {
    throw std::invalid_argument("Adam::step: " + std::to_string(parameters.size()) + " parameters and " +
                                std::to_string(gradient.size()) + " gradient values, Adam has " +
                                std::to_string(m_.size()));
  }
  ++steps_;
  const auto t = static_cast<double>(steps_);
  // The bias corrections in double: beta2^t is 1 - 1e-3 t for small t, which float would round.
  const auto step_size = static_cast<Scalar>(config_.learning_rate / (1.0 - std::pow(config_.beta1, t)));
  const auto root_correction = static_cast<Scalar>(1.0 / std::sqrt(1.0 - std::pow(config_.beta2, t)));
  const auto beta1 = static_cast<Scalar>(config_.beta1), beta2 = static_cast<Scalar>(config_.beta2);
  const auto eps = static_cast<Scalar>(config_.epsilon);
  // A plain loop, not Eigen: Eigen splits a loop over a heap vector into scalar and SIMD parts by its
  // address, and its SIMD part fuses multiply-adds that the scalar part rounds twice, so that the same
  // numbers at another address (a second training in one process) would give other bits. Every operation
  // here is correctly rounded element by element, whichever way the compiler vectorises it.
  const Scalar one_minus_beta1 = Scalar(1) - beta1, one_minus_beta2 = Scalar(1) - beta2;
  Scalar* theta = parameters.data();
  Scalar* m = m_.data();
  Scalar* v = v_.data();
  const Scalar* grad = gradient.data();
  for (std::size_t i = 0; i < m_.size(); ++i) {
    const Scalar g = grad[i];
    const Scalar mi = beta1 * m[i] + one_minus_beta1 * g;
    const Scalar vi = beta2 * v[i] + one_minus_beta2 * (g * g);
    m[i] = mi;
    v[i] = vi;
    theta[i] -= step_size * mi / (std::sqrt(vi) * root_correction + eps);
  }
}

template <typename Scalar>
void Adam<Scalar>::reset() {
  steps_ = 0;
  std::fill(m_.begin(), m_.end(), Scalar(0));
  std::fill(v_.begin(), v_.end(), Scalar(0));
}

template <typename Scalar>
void Adam<Scalar>::set_learning_rate(double learning_rate) {
  AdamConfig config = config_;
  config.learning_rate = learning_rate;
  config.validate();
  config_ = config;
}

template <typename Scalar>
void Adam<Scalar>::set_state(std::int64_t step_count, std::span<const Scalar> first_moment,
                             std::span<const Scalar> second_moment) {
  if (step_count < 0 || first_moment.size() != m_.size() || second_moment.size() != v_.size()) {
    throw std::invalid_argument("Adam::set_state: step " + std::to_string(step_count) + " with moments of " +
                                std::to_string(first_moment.size()) + " and " + std::to_string(second_moment.size()) +
                                " values, Adam has " + std::to_string(m_.size()));
  }
  steps_ = step_count;
  std::copy(first_moment.begin(), first_moment.end(), m_.begin());
  std::copy(second_moment.begin(), second_moment.end(), v_.begin());
}

template <typename Scalar>
double global_norm(std::span<const Scalar> gradient) {
  double sum = 0.0;
  for (const Scalar x : gradient) sum += static_cast<double>(x) * static_cast<double>(x);
  return std::sqrt(sum);
}

template <typename Scalar>
double clip_global_norm(std::span<Scalar> gradient, double max_norm) {
  if (!(max_norm > 0.0)) throw std::invalid_argument("clip_global_norm: max_norm = " + std::to_string(max_norm) + ", must be > 0");
  const double norm = global_norm(std::span<const Scalar>(gradient));
  if (norm > max_norm) {
    const auto scale = static_cast<Scalar>(max_norm / norm);
    for (Scalar& x : gradient) x *= scale;
  }
  return norm;
}

template float huber<float>(float, float);
template double huber<double>(double, double);
template float huber_gradient<float>(float, float);
template double huber_gradient<double>(double, double);
template class Adam<float>;
template class Adam<double>;
template double global_norm<float>(std::span<const float>);
template double global_norm<double>(std::span<const double>);
template double clip_global_norm<float>(std::span<float>, double);
template double clip_global_norm<double>(std::span<double>, double);

}  // namespace uavsim::nn

#pragma GCC visibility pop
