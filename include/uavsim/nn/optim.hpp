#pragma once
// The loss and the optimiser of the set Q-network's training: the Huber loss, Adam (Kingma and Ba,
// "Adam: A Method for Stochastic Optimization", ICLR 2015, Algorithm 1, with bias correction) and
// clipping of the global gradient norm (Pascanu, Mikolov and Bengio, ICML 2013). The equations are at the
// top of src/nn/optim.cpp.

#include <cstdint>
#include <span>
#include <vector>

#pragma GCC visibility push(default)

namespace uavsim::nn {

/// The Huber loss of an error x: x^2 / 2 where |x| <= delta, delta (|x| - delta / 2) beyond (delta > 0).
template <typename Scalar>
Scalar huber(Scalar x, Scalar delta);
/// dHuber/dx: x where |x| <= delta, delta sign(x) beyond.
template <typename Scalar>
Scalar huber_gradient(Scalar x, Scalar delta);

/// Adam's settings (the paper's defaults but the learning rate).
struct AdamConfig {
  double learning_rate = 1e-3;  ///< alpha, > 0
  double beta1 = 0.9;           ///< decay of the first moment, in [0, 1)
  double beta2 = 0.999;         ///< decay of the second moment, in [0, 1)
  double epsilon = 1e-8;        ///< added to sqrt(v_hat), > 0
  /// Throws InputError naming the first setting out of its range.
  void validate() const;
};

/// Adam's state for a flat vector of parameters: the two moments and the step count.
template <typename Scalar>
class Adam {
 public:
  /// Moments at zero for `parameter_count` parameters; throws InputError on a bad config.
  explicit Adam(std::size_t parameter_count, const AdamConfig& config = {});

  /// One step: the moments take `gradient` in, then `parameters` move against the bias-corrected first
  /// moment over the root of the second. Both spans have parameter_count() values (else
  /// std::invalid_argument).
  void step(std::span<Scalar> parameters, std::span<const Scalar> gradient);
  /// Moments back to zero, step count 0.
  void reset();

  const AdamConfig& config() const { return config_; }  ///< as constructed
  /// A new learning rate from the next step on (a schedule); throws InputError unless > 0.
  void set_learning_rate(double learning_rate);
  std::size_t parameter_count() const { return m_.size(); }  ///< the size of the moments
  std::int64_t step_count() const { return steps_; }          ///< t, the steps taken
  std::span<const Scalar> first_moment() const { return m_; }   ///< m
  std::span<const Scalar> second_moment() const { return v_; }  ///< v
  /// Restores a saved state (t, m, v); throws std::invalid_argument on other sizes or t < 0.
  void set_state(std::int64_t step_count, std::span<const Scalar> first_moment,
                 std::span<const Scalar> second_moment);

 private:
  AdamConfig config_;
  std::int64_t steps_ = 0;
  std::vector<Scalar> m_;
  std::vector<Scalar> v_;
};

/// The Euclidean norm of `gradient` (summed in double, in index order).
template <typename Scalar>
double global_norm(std::span<const Scalar> gradient);
/// Scales `gradient` so that its norm is at most `max_norm` (> 0, else std::invalid_argument): by
/// max_norm / norm when the norm is larger, not at all otherwise. Returns the norm before clipping.
template <typename Scalar>
double clip_global_norm(std::span<Scalar> gradient, double max_norm);

extern template float huber<float>(float, float);
extern template double huber<double>(double, double);
extern template float huber_gradient<float>(float, float);
extern template double huber_gradient<double>(double, double);
extern template class Adam<float>;
extern template class Adam<double>;
extern template double global_norm<float>(std::span<const float>);
extern template double global_norm<double>(std::span<const double>);
extern template double clip_global_norm<float>(std::span<float>, double);
extern template double clip_global_norm<double>(std::span<double>, double);

}  // namespace uavsim::nn

#pragma GCC visibility pop
