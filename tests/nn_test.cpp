// Unit tests of the neural-network library (uavsim_nn): the set Q-network's gradients against central
// finite differences, its symmetries, the batched and threaded passes, the loss, Adam and clipping against
// values computed by hand from their formulas, and the Double DQN update against its formula evaluated
// with the networks' own single-set forwards.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "uavsim/common/errors.hpp"
#include "uavsim/common/rng.hpp"
#include "uavsim/learn/double_q_update.hpp"
#include "uavsim/nn/batch_runner.hpp"
#include "uavsim/nn/init.hpp"
#include "uavsim/nn/optim.hpp"
#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/nn/worker_pool.hpp"

namespace {

using namespace uavsim;
using nn::Architecture;
using nn::SetBatch;
using nn::SetQConfig;
using nn::SetQNetwork;

template <typename Scalar>
nn::RowMatrix<Scalar> random_items(int rows, int cols, Rng& rng) {
  nn::RowMatrix<Scalar> items(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) items(i, j) = static_cast<Scalar>(2.0 * rng.uniform01() - 1.0);
  }
  return items;
}

template <typename Scalar>
nn::Vector<Scalar> random_vector(int size, Rng& rng) {
  nn::Vector<Scalar> v(size);
  for (int i = 0; i < size; ++i) v[i] = static_cast<Scalar>(2.0 * rng.uniform01() - 1.0);
  return v;
}

// Every parameter, biases included, drawn from U(-scale, scale): no parameter is zero, so every path of
// the network carries a gradient.
template <typename Scalar>
void randomise(SetQNetwork<Scalar>& network, Rng& rng, double scale = 0.6) {
  for (Scalar& p : network.parameters()) p = static_cast<Scalar>(scale * (2.0 * rng.uniform01() - 1.0));
}

SetQConfig small_config(Architecture architecture) {
  SetQConfig config;
  config.item_features = 3;
  config.global_features = 2;
  config.encoder_width = 5;
  config.context_width = 4;
  config.scorer_width = 6;
  config.architecture = architecture;
  return config;
}

template <typename Scalar>
SetBatch<Scalar> random_batch(const SetQConfig& config, const std::vector<int>& sizes, Rng& rng) {
  SetBatch<Scalar> batch(config.item_features, config.global_features);
  for (int m : sizes) {
    const auto items = random_items<Scalar>(m, config.item_features, rng);  // before the globals, on any compiler
    batch.add_set(items, random_vector<Scalar>(config.global_features, rng));
  }
  return batch;
}

// ---- configuration and layout -------------------------------------------------------------------------

TEST(SetQNetwork, ParameterCountAtDefaultsIsUnder100kForBothArchitectures) {
  SetQConfig config;
  config.item_features = 16;
  config.global_features = 16;
  // By hand, H = C = S = 64, F = G = 16: encoder (64*16 + 64) + (64*64 + 64), context 64*(2*64 + 16) + 64,
  // scorer 64*(64 + 64) + 64, 64*64 + 64, 64 + 1.
  const std::size_t pooled = (64 * 16 + 64) + (64 * 64 + 64) + (64 * 144 + 64) + (64 * 128 + 64) + (64 * 64 + 64) + 65;
  EXPECT_EQ(pooled, 27009u);
  EXPECT_EQ(nn::parameter_count(config), pooled);
  EXPECT_EQ(SetQNetwork<float>(config).parameter_count(), pooled);
  config.architecture = Architecture::attention;
  const std::size_t attention = pooled + 3 * 64 * 64 + 64 * 64;  // W_q, W_k, W_v, W_o
  EXPECT_EQ(nn::parameter_count(config), attention);
  EXPECT_LT(pooled, 100000u);
  EXPECT_LT(attention, 100000u);
}

TEST(SetQNetwork, BlocksTileTheFlatVectorInOrder) {
  for (Architecture architecture : {Architecture::pooled, Architecture::attention}) {
    const SetQNetwork<float> network(small_config(architecture));
    std::size_t offset = 0;
    for (const auto& block : network.parameter_blocks()) {
      EXPECT_EQ(block.offset, offset) << block.name;
      offset += block.size();
    }
    EXPECT_EQ(offset, network.parameter_count());
    EXPECT_EQ(network.block("scorer.1.weight").cols, 5 + 4);          // [h ; c]
    EXPECT_EQ(network.block("context.weight").cols, 2 * 5 + 2);       // [mean ; max ; g]
    EXPECT_THROW(network.block("no.such.block"), std::invalid_argument);
  }
  EXPECT_EQ(SetQNetwork<float>(small_config(Architecture::attention)).block("attention.qkv.weight").rows, 15);
}

TEST(SetQNetwork, BadConfigNamesTheField) {
  SetQConfig config = small_config(Architecture::pooled);
  config.item_features = 0;
  try {
    SetQNetwork<float> network(config);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("item_features = 0"), std::string::npos) << error.what();
  }
  config = small_config(Architecture::pooled);
  config.scorer_width = -3;
  EXPECT_THROW(SetQNetwork<double>{config}, InputError);
  EXPECT_EQ(nn::architecture_from_string("attention"), Architecture::attention);
  EXPECT_THROW(nn::architecture_from_string("transformer"), InputError);
}

// ---- initialisation -----------------------------------------------------------------------------------

TEST(NnInit, HeAndXavierBoundsVarianceAndReproducibility) {
  Rng rng(7);
  std::vector<double> w(20000);
  nn::he_uniform<double>(w, 50, rng);
  const double he_bound = std::sqrt(6.0 / 50);
  double sum2 = 0.0;
  for (double x : w) {
    ASSERT_LE(std::abs(x), he_bound);
    sum2 += x * x;
  }
  EXPECT_NEAR(sum2 / w.size(), 2.0 / 50, 0.05 * 2.0 / 50);  // He: Var w = 2 / fan_in
  nn::xavier_uniform<double>(w, 30, 10, rng);
  sum2 = 0.0;
  for (double x : w) {
    ASSERT_LE(std::abs(x), std::sqrt(6.0 / 40));
    sum2 += x * x;
  }
  EXPECT_NEAR(sum2 / w.size(), 2.0 / 40, 0.05 * 2.0 / 40);  // Xavier: Var w = 2 / (in + out)

  SetQConfig config = small_config(Architecture::attention);
  Rng a(11), b(11);
  const SetQNetwork<float> first(config, a), second(config, b);
  EXPECT_TRUE(std::equal(first.parameters().begin(), first.parameters().end(), second.parameters().begin()));
  for (const auto& block : first.parameter_blocks()) {
    const auto values = first.parameters().subspan(block.offset, block.size());
    const bool all_zero = std::all_of(values.begin(), values.end(), [](float x) { return x == 0.0f; });
    EXPECT_EQ(all_zero, block.name.ends_with(".bias")) << block.name;
  }
}

// ---- gradients against finite differences -------------------------------------------------------------

// L(theta) = sum_b dq_b Q_b(theta) over the chosen items: backward_chosen() against central differences of
// step 1e-6 for every parameter, in double. Sets of sizes 1, 2 and 7, and an empty one (whose dq must be
// ignored). With every parameter and input drawn from continuous distributions, two items tie for a
// feature's max only where the ReLU leaves them at 0, where the gradient is 0 either way.
void check_gradients(Architecture architecture) {
  const SetQConfig config = small_config(architecture);
  Rng rng(architecture == Architecture::pooled ? 101 : 202);
  SetQNetwork<double> network(config);
  randomise(network, rng);
  const SetBatch<double> batch = random_batch<double>(config, {1, 2, 0, 7}, rng);
  const std::vector<int> chosen{0, 1, 0, 4};
  const std::vector<double> dq{0.7, -1.3, 5.0, 0.9};
  nn::SetQTape<double> tape;
  std::vector<double> q(4), gradient(network.parameter_count(), 0.0);
  network.forward_chosen(batch, 0, 4, chosen, tape, q);
  EXPECT_EQ(q[2], 0.0);  // the empty set
  network.backward_chosen(tape, dq, gradient);

  auto loss = [&] {
    std::vector<double> values(4);
    nn::SetQTape<double> scratch;
    network.forward_chosen(batch, 0, 4, chosen, scratch, values);
    return dq[0] * values[0] + dq[1] * values[1] + dq[3] * values[3];
  };
  const double step = 1e-6, rtol = 1e-5, atol = 1e-8;
  double worst = 0.0;
  for (const auto& block : network.parameter_blocks()) {
    double largest = 0.0;
    for (std::size_t i = block.offset; i < block.offset + block.size(); ++i) {
      double& p = network.parameters()[i];
      const double saved = p;
      p = saved + step;
      const double up = loss();
      p = saved - step;
      const double down = loss();
      p = saved;
      const double numeric = (up - down) / (2 * step);
      const double error = std::abs(numeric - gradient[i]);
      EXPECT_LE(error, rtol * std::max(std::abs(numeric), std::abs(gradient[i])) + atol)
          << block.name << " [" << i - block.offset << "]: analytic " << gradient[i] << ", numeric " << numeric;
      worst = std::max(worst, error / (std::abs(numeric) + 1e-12));
      largest = std::max(largest, std::abs(gradient[i]));
    }
    EXPECT_GT(largest, 1e-4) << block.name << " gets no gradient: the check would not see it";
  }
  testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(SetQNetwork, PooledGradientsMatchFiniteDifferences) { check_gradients(Architecture::pooled); }

TEST(SetQNetwork, AttentionGradientsMatchFiniteDifferences) { check_gradients(Architecture::attention); }

// Eigen blocks a product's depth by the CPU's cache sizes, so the same gradient sums in another order on a
// CPU with other caches (here, as if on one with 16 KiB of L1 and 256 KiB of L2: a weight gradient over the
// 3000 items of a set). Every network pins the sizes when it is built, so the products give the same bits
// whatever the machine's caches.
TEST(SetQNetwork, PinsEigensBlockingSoThatGradientsDoNotDependOnTheCpusCaches) {
  const SetQConfig config = small_config(Architecture::pooled);
  Rng rng(31);
  SetQNetwork<float> network(config);
  randomise(network, rng);
  EXPECT_EQ(nn::gemm_blocking(), nn::kGemmBlockingCacheBytes);
  const SetBatch<float> batch = random_batch<float>(config, {3000}, rng);
  auto gradient = [&] {
    nn::SetQTape<float> tape;
    std::vector<float> q(1), g(network.parameter_count(), 0.0f);
    network.forward_chosen(batch, 0, 1, std::vector<int>{17}, tape, q);
    network.backward_chosen(tape, std::vector<float>{1.0f}, g);
    return g;
  };
  const std::vector<float> pinned = gradient();
  nn::set_gemm_blocking(16384, 262144, 8388608);  // another CPU's
  EXPECT_EQ(nn::gemm_blocking(), (std::array<long, 3>{16384, 262144, 8388608}));
  const std::vector<float> other_cpu = gradient();
  const SetQNetwork<float> another(config);  // pins again
  EXPECT_EQ(nn::gemm_blocking(), nn::kGemmBlockingCacheBytes);
  EXPECT_TRUE(gradient() == pinned) << "the same product, other bits after pinning";
  // The check has teeth only while other caches change the bits: they do with Eigen 3.4.
  EXPECT_FALSE(other_cpu == pinned) << "other cache sizes gave the same bits: Eigen no longer blocks by them";
}

// The max's gradient goes to the item that attains it: a set where item 1 has the larger value of every
// feature, checked on the first encoder bias with the context reading the max only.
TEST(SetQNetwork, MaxPoolingSendsItsGradientToTheArgmaxItem) {
  SetQConfig config;
  config.item_features = 1;
  config.global_features = 0;
  config.encoder_width = 1;
  config.context_width = 1;
  config.scorer_width = 1;
  SetQNetwork<double> network(config);
  auto set = [&](const char* name, std::initializer_list<double> values) {
    std::copy(values.begin(), values.end(), network.parameters().begin() + network.block(name).offset);
  };
  // h = ReLU(1 * ReLU(x)); c = ReLU(0 * mean + 1 * max); z = ReLU(0 * h + 1 * c); y = ReLU(z); Q = y.
  set("encoder.1.weight", {1.0});
  set("encoder.2.weight", {1.0});
  set("context.weight", {0.0, 1.0});
  set("scorer.1.weight", {0.0, 1.0});
  set("scorer.2.weight", {1.0});
  set("scorer.out.weight", {1.0});
  SetBatch<double> batch(1, 0);
  nn::RowMatrix<double> items(3, 1);
  items << 0.5, 2.0, 1.0;
  batch.add_set(items, nn::Vector<double>(0));
  nn::SetQTape<double> tape;
  std::vector<double> q(1), gradient(network.parameter_count(), 0.0);
  const std::vector<int> chosen{0};
  network.forward_chosen(batch, 0, 1, chosen, tape, q);
  EXPECT_DOUBLE_EQ(q[0], 2.0);  // Q = max_i x_i
  network.backward_chosen(tape, std::vector<double>{1.0}, gradient);
  // dQ/dW1 = x of the argmax item (2.0), not of the chosen one (0.5) nor of the mean.
  EXPECT_DOUBLE_EQ(gradient[network.block("encoder.1.weight").offset], 2.0);
  EXPECT_DOUBLE_EQ(gradient[network.block("encoder.1.bias").offset], 1.0);
}

// ---- the loss, Adam, clipping -------------------------------------------------------------------------

TEST(NnOptim, HuberValueAndGradientOnBothSidesOfDelta) {
  EXPECT_DOUBLE_EQ(nn::huber(0.5, 1.0), 0.125);           // 0.5^2 / 2
  EXPECT_DOUBLE_EQ(nn::huber_gradient(0.5, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(nn::huber(-0.5, 1.0), 0.125);
  EXPECT_DOUBLE_EQ(nn::huber_gradient(-0.5, 1.0), -0.5);
  EXPECT_DOUBLE_EQ(nn::huber(2.5, 1.0), 2.0);             // 1 (2.5 - 0.5)
  EXPECT_DOUBLE_EQ(nn::huber_gradient(2.5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(nn::huber(-2.5, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(nn::huber_gradient(-2.5, 1.0), -1.0);
  EXPECT_DOUBLE_EQ(nn::huber(3.0, 2.0), 4.0);             // 2 (3 - 1)
  EXPECT_DOUBLE_EQ(nn::huber_gradient(-3.0, 2.0), -2.0);
  EXPECT_FLOAT_EQ(nn::huber(1.5f, 2.0f), 1.125f);         // inside delta = 2
  for (double x : {-2.7, -1.3, -0.4, 0.3, 0.95, 1.05, 2.2}) {  // the gradient is the loss's derivative
    const double h = 1e-6;
    EXPECT_NEAR((nn::huber(x + h, 1.0) - nn::huber(x - h, 1.0)) / (2 * h), nn::huber_gradient(x, 1.0), 1e-8) << x;
  }
}

TEST(NnOptim, AdamStepsMatchTheFormulasByHand) {
  nn::AdamConfig config;
  config.learning_rate = 0.1;
  nn::Adam<double> adam(3, config);
  std::vector<double> p{1.0, -2.0, 0.5};
  const std::vector<double> g1{0.2, -0.4, 0.0}, g2{-0.1, 0.3, 0.5};
  adam.step(p, g1);
  // t = 1: m = 0.1 g, v = 0.001 g^2, m_hat = g, v_hat = g^2: p -= 0.1 g / (|g| + 1e-8).
  EXPECT_DOUBLE_EQ(p[0], 1.0 - 0.1 * 0.2 / (0.2 + 1e-8));
  EXPECT_DOUBLE_EQ(p[1], -2.0 + 0.1 * 0.4 / (0.4 + 1e-8));
  EXPECT_DOUBLE_EQ(p[2], 0.5);
  const std::vector<double> after_one = p;
  adam.step(p, g2);
  for (int i = 0; i < 3; ++i) {  // t = 2, from the moments of t = 1
    const double m = 0.9 * (0.1 * g1[i]) + 0.1 * g2[i];
    const double v = 0.999 * (0.001 * g1[i] * g1[i]) + 0.001 * g2[i] * g2[i];
    const double m_hat = m / (1 - 0.9 * 0.9), v_hat = v / (1 - 0.999 * 0.999);
    EXPECT_NEAR(p[i], after_one[i] - 0.1 * m_hat / (std::sqrt(v_hat) + 1e-8), 1e-14) << i;
    EXPECT_NEAR(adam.first_moment()[i], m, 1e-16);
    EXPECT_NEAR(adam.second_moment()[i], v, 1e-16);
  }
  EXPECT_EQ(adam.step_count(), 2);
  std::vector<float> wrong(2);
  nn::Adam<float> small(3);
  EXPECT_THROW(small.step(wrong, wrong), std::invalid_argument);
  config.beta2 = 1.0;
  EXPECT_THROW(nn::Adam<double>(3, config), InputError);
}

TEST(NnOptim, ClippingRescalesToTheMaxNormExactly) {
  std::vector<double> g{3.0, 4.0, 0.0};
  EXPECT_DOUBLE_EQ(nn::clip_global_norm<double>(g, 1.0), 5.0);
  EXPECT_DOUBLE_EQ(g[0], 0.6);
  EXPECT_DOUBLE_EQ(g[1], 0.8);
  EXPECT_NEAR(nn::global_norm<double>(g), 1.0, 1e-15);
  std::vector<float> small{0.3f, -0.4f};
  EXPECT_NEAR(nn::clip_global_norm<float>(small, 10.0), 0.5, 1e-7);  // below the max: unchanged
  EXPECT_EQ(small[0], 0.3f);
  EXPECT_EQ(small[1], -0.4f);
  std::vector<float> large(1000, 1.0f);  // norm sqrt(1000)
  nn::clip_global_norm<float>(large, 10.0);
  EXPECT_NEAR(nn::global_norm<float>(large), 10.0, 1e-5);
}

// ---- symmetries and equivalences ----------------------------------------------------------------------

TEST(SetQNetwork, PermutingTheItemsPermutesTheQValues) {
  for (Architecture architecture : {Architecture::pooled, Architecture::attention}) {
    SetQConfig config;
    config.item_features = 6;
    config.global_features = 3;
    config.architecture = architecture;
    Rng rng(5);
    SetQNetwork<float> network(config, rng);
    const auto items = random_items<float>(9, 6, rng);
    const auto globals = random_vector<float>(3, rng);
    const auto q = network.q_values(items, globals);
    const std::vector<float> original(q.begin(), q.end());
    const std::vector<int> permutation{4, 0, 8, 2, 7, 1, 6, 3, 5};
    nn::RowMatrix<float> permuted(9, 6);
    for (int i = 0; i < 9; ++i) permuted.row(i) = items.row(permutation[i]);
    const auto q_permuted = network.q_values(permuted, globals);
    bool all_equal = true;
    for (int i = 0; i < 9; ++i) {
      EXPECT_NEAR(q_permuted[i], original[permutation[i]], 1e-5f * (1 + std::abs(original[permutation[i]])))
          << nn::to_string(architecture) << " item " << i;
      all_equal = all_equal && original[i] == original[0];
    }
    EXPECT_FALSE(all_equal) << "the items' Q-values should differ";
  }
}

TEST(SetQNetwork, ChosenItemForwardEqualsAllItemsForwardAtThatItem) {
  for (Architecture architecture : {Architecture::pooled, Architecture::attention}) {
    const SetQConfig config = small_config(architecture);
    Rng rng(9);
    SetQNetwork<float> network(config);
    randomise(network, rng);
    const SetBatch<float> batch = random_batch<float>(config, {4, 1, 6, 3}, rng);
    nn::SetQTape<float> tape;
    std::vector<float> all(static_cast<std::size_t>(batch.item_count()));
    network.forward_all(batch, 0, 4, tape, all);
    for (int k = 0; k < 6; ++k) {  // every item index in turn (capped by each set's size)
      std::vector<int> chosen(4);
      for (int b = 0; b < 4; ++b) chosen[b] = std::min(k, batch.item_count(b) - 1);
      std::vector<float> q(4);
      network.forward_chosen(batch, 0, 4, chosen, tape, q);
      for (int b = 0; b < 4; ++b) {
        const float expected = all[static_cast<std::size_t>(batch.offsets()[b] + chosen[b])];
        EXPECT_NEAR(q[b], expected, 1e-5f * (1 + std::abs(expected))) << "set " << b << " item " << chosen[b];
      }
    }
    std::vector<float> q(4);
    EXPECT_THROW(network.forward_chosen(batch, 0, 4, std::vector<int>{0, 1, 0, 0}, tape, q),
                 std::invalid_argument);  // set 1 has one item
  }
}

TEST(SetQBatch, BatchForwardEqualsPerSetForwards) {
  for (Architecture architecture : {Architecture::pooled, Architecture::attention}) {
    SetQConfig config;
    config.item_features = 5;
    config.global_features = 2;
    config.architecture = architecture;
    Rng rng(13);
    SetQNetwork<float> network(config, rng);
    const std::vector<int> sizes{3, 1, 12, 7, 0, 20, 2, 5, 9, 1, 4};
    const SetBatch<float> batch = random_batch<float>(config, sizes, rng);
    nn::WorkerPool pool(2);
    nn::SetQBatchRunner<float> runner(pool, 4);
    std::vector<float> q(static_cast<std::size_t>(batch.item_count()));
    runner.forward_all(network, batch, q);
    for (int b = 0; b < batch.set_count(); ++b) {
      if (batch.item_count(b) == 0) continue;
      const auto alone = network.q_values(batch.items(b), batch.globals(b));
      for (int i = 0; i < batch.item_count(b); ++i) {
        const float batched = q[static_cast<std::size_t>(batch.offsets()[b] + i)];
        EXPECT_NEAR(batched, alone[i], 1e-5f * (1 + std::abs(alone[i]))) << "set " << b << " item " << i;
      }
    }
  }
}

// ---- threads ------------------------------------------------------------------------------------------

TEST(NnWorkerPool, RunsEveryTaskOnceAndRethrows) {
  for (int threads : {1, 2, 3}) {
    nn::WorkerPool pool(threads);
    std::vector<int> hits(37, 0);
    for (int round = 0; round < 50; ++round) pool.run(37, [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 50; })) << threads;
    EXPECT_THROW(pool.run(5, [](int i) { if (i == 3) throw std::runtime_error("task 3"); }), std::runtime_error);
    pool.run(2, [&](int i) { hits[static_cast<std::size_t>(i)] = -1; });  // usable after an error
    EXPECT_EQ(hits[1], -1);
  }
  EXPECT_THROW(nn::WorkerPool(0), InputError);
}

TEST(NnWorkerPool, ChunkBoundsCoverTheBatchInOrder) {
  const std::vector<int> offsets{0, 5, 5, 30, 31, 40, 60};  // 6 sets
  std::vector<int> bounds;
  nn::chunk_bounds(offsets, {}, 3, bounds);
  ASSERT_EQ(bounds.size(), 4u);
  EXPECT_EQ(bounds.front(), 0);
  EXPECT_EQ(bounds.back(), 6);
  EXPECT_TRUE(std::is_sorted(bounds.begin(), bounds.end()));
  // Costs 6, 1, 26, 2, 10, 21 (items + 1), 66 in all; the cost before each set is 0, 6, 7, 33, 35, 45, 66:
  // chunk 1 starts at the first set with 22 before it (set 3), chunk 2 at the first with 44 (set 5).
  EXPECT_EQ(bounds, (std::vector<int>{0, 3, 5, 6}));
  nn::chunk_bounds(std::vector<int>{0}, {}, 2, bounds);  // no set
  EXPECT_EQ(bounds, (std::vector<int>{0, 0, 0}));
  nn::chunk_bounds(offsets, {}, 10, bounds);  // more chunks than sets: some are empty
  EXPECT_EQ(bounds.back(), 6);
  EXPECT_TRUE(std::is_sorted(bounds.begin(), bounds.end()));
}

template <typename Scalar>
learn::TransitionBatch<Scalar> random_transitions(const SetQConfig& config, int size, int max_items, Rng& rng) {
  learn::TransitionBatch<Scalar> batch(config.item_features, config.global_features);
  for (int b = 0; b < size; ++b) {
    const int m = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(max_items)));
    const int next = b % 7 == 3 ? 0 : m - 1 + static_cast<int>(rng.below(2));  // some terminal, empty s'
    // One draw after another: the order of a call's arguments is unspecified, and the batch should be the
    // same whatever the compiler.
    const auto items = random_items<Scalar>(m, config.item_features, rng);
    const auto globals = random_vector<Scalar>(config.global_features, rng);
    const int action = static_cast<int>(rng.below(static_cast<std::uint32_t>(m)));
    const auto reward = static_cast<Scalar>(rng.uniform01() - 0.5);
    const auto next_items = random_items<Scalar>(next, config.item_features, rng);
    const auto next_globals = random_vector<Scalar>(config.global_features, rng);
    batch.add(items, globals, action, reward, next == 0 ? Scalar(0) : Scalar(0.9), next_items, next_globals);
  }
  return batch;
}

TEST(SetQBatch, ResultsAreBitIdenticalWithOneTwoAndThreeThreads) {
  for (Architecture architecture : {Architecture::pooled, Architecture::attention}) {
    SetQConfig config;
    config.item_features = 7;
    config.global_features = 3;
    config.encoder_width = 32;
    config.context_width = 16;
    config.scorer_width = 24;
    config.architecture = architecture;
    Rng rng(17);
    const SetQNetwork<float> initial(config, rng);
    const auto batch = random_transitions<float>(config, 40, 15, rng);

    std::vector<std::vector<float>> gradients, forwards, parameters;
    std::vector<double> losses;
    for (int threads : {1, 2, 3}) {
      nn::WorkerPool pool(threads);
      nn::SetQBatchRunner<float> runner(pool, 8);
      std::vector<float> q_all(static_cast<std::size_t>(batch.states.item_count()));
      runner.forward_all(initial, batch.states, q_all);
      std::vector<float> q(40), gradient(initial.parameter_count());
      runner.forward_chosen(initial, batch.states, batch.actions, q);
      std::vector<float> dq(40);
      for (int b = 0; b < 40; ++b) dq[static_cast<std::size_t>(b)] = std::sin(static_cast<float>(b));
      runner.backward_chosen(initial, dq, gradient);
      forwards.push_back(q_all);
      gradients.push_back(gradient);

      SetQNetwork<float> online = initial, target = initial;
      nn::Adam<float> adam(online.parameter_count());
      learn::DoubleQUpdate<float> update({}, pool);
      double loss = 0.0;
      for (int step = 0; step < 3; ++step) loss += update.update(online, target, adam, batch).loss;
      losses.push_back(loss);
      parameters.emplace_back(online.parameters().begin(), online.parameters().end());
    }
    for (std::size_t i = 1; i < gradients.size(); ++i) {
      EXPECT_TRUE(forwards[i] == forwards[0]) << nn::to_string(architecture);
      EXPECT_TRUE(gradients[i] == gradients[0]) << nn::to_string(architecture);
      EXPECT_TRUE(parameters[i] == parameters[0]) << nn::to_string(architecture);
      EXPECT_EQ(losses[i], losses[0]) << nn::to_string(architecture);
    }
    EXPECT_FALSE(parameters[0] == std::vector<float>(initial.parameters().begin(), initial.parameters().end()));
  }
}

// ---- target updates -----------------------------------------------------------------------------------

TEST(SetQNetwork, HardCopyAndPolyakAveraging) {
  const SetQConfig config = small_config(Architecture::pooled);
  Rng rng(3);
  const SetQNetwork<double> online(config, rng);
  SetQNetwork<double> target(config, rng);
  const std::vector<double> before(target.parameters().begin(), target.parameters().end());
  learn::DoubleQUpdate<double>::polyak_update(target, online, 0.25);
  for (std::size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(target.parameters()[i], 0.25 * online.parameters()[i] + 0.75 * before[i], 1e-15);
  }
  learn::DoubleQUpdate<double>::hard_update(target, online);
  EXPECT_TRUE(std::equal(target.parameters().begin(), target.parameters().end(), online.parameters().begin()));
  SetQNetwork<double> other(small_config(Architecture::attention));
  EXPECT_THROW(other.copy_from(online), std::invalid_argument);
  EXPECT_THROW(target.blend_from(online, 1.5), std::invalid_argument);
}

// ---- the Double DQN update ----------------------------------------------------------------------------

TEST(DoubleQUpdate, TargetsMatchTheFormulaWithTheNetworksOwnForwards) {
  SetQConfig config;
  config.item_features = 2;
  config.global_features = 1;
  config.encoder_width = 3;
  config.context_width = 2;
  config.scorer_width = 3;
  Rng rng(23);
  SetQNetwork<double> online(config), target(config);
  randomise(online, rng);
  randomise(target, rng);
  learn::TransitionBatch<double> batch(2, 1);
  std::vector<nn::RowMatrix<double>> s, next;
  std::vector<nn::Vector<double>> g, next_g;
  // Transition 1 ends in an empty s' with d = 0.9 (no next state: no bootstrap, whatever d), transition 2
  // has d = 0 and a non-empty s', transition 3 an empty s' with d = 0 (the usual terminal transition).
  const std::vector<int> sizes{3, 2, 4, 2}, next_sizes{6, 0, 3, 0};
  const std::vector<int> actions{2, 0, 1, 1};
  const std::vector<double> rewards{0.5, -1.0, 2.0, -0.25}, discounts{0.9, 0.9, 0.0, 0.0};
  const int size = 4;
  for (int b = 0; b < size; ++b) {
    s.push_back(random_items<double>(sizes[b], 2, rng));
    g.push_back(random_vector<double>(1, rng));
    next.push_back(random_items<double>(next_sizes[b], 2, rng));
    next_g.push_back(random_vector<double>(1, rng));
    batch.add(s[b], g[b], actions[b], rewards[b], discounts[b], next[b], next_g[b]);
  }
  nn::WorkerPool pool(2);
  learn::DoubleQUpdate<double> update({}, pool);
  std::vector<double> q(size), y(size);
  std::vector<int> a_star(size);
  update.evaluate(online, target, batch, q, y, a_star);

  std::vector<double> expected_y(size), expected_q(size);
  bool double_differs_from_single = false;
  for (int b = 0; b < size; ++b) {
    const auto q_s = online.q_values(s[b], g[b]);
    expected_q[b] = q_s[actions[b]];
    if (next_sizes[b] == 0) {
      EXPECT_EQ(a_star[b], -1);
      expected_y[b] = rewards[b];  // no next state, no bootstrap
      continue;
    }
    const auto q_online_next = online.q_values(next[b], next_g[b]);
    const std::vector<double> online_next(q_online_next.begin(), q_online_next.end());
    const int best = static_cast<int>(std::max_element(online_next.begin(), online_next.end()) - online_next.begin());
    EXPECT_EQ(a_star[b], best);
    const auto q_target_next = target.q_values(next[b], next_g[b]);
    expected_y[b] = rewards[b] + discounts[b] * q_target_next[best];
    // Double DQN, not DQN: the target is read at the online network's argmax, not at its own max.
    const double target_max = *std::max_element(q_target_next.begin(), q_target_next.end());
    double_differs_from_single = double_differs_from_single || target_max != q_target_next[best];
  }
  EXPECT_TRUE(double_differs_from_single) << "the batch cannot tell Double DQN from DQN";
  EXPECT_DOUBLE_EQ(y[1], -1.0);   // empty s'
  EXPECT_DOUBLE_EQ(y[2], 2.0);    // d = 0
  EXPECT_DOUBLE_EQ(y[3], -0.25);  // empty s', d = 0
  for (int b = 0; b < size; ++b) {
    EXPECT_NEAR(q[b], expected_q[b], 1e-12) << b;
    EXPECT_NEAR(y[b], expected_y[b], 1e-12) << b;
  }

  // One update: the loss is the mean Huber of Q - y, and the gradient (before clipping, which a norm of
  // 1e6 leaves alone) is the network's backward pass of dq = Huber'(Q - y) / B.
  learn::DoubleQConfig settings;
  settings.max_gradient_norm = 1e6;
  learn::DoubleQUpdate<double> learner(settings, pool);
  nn::Adam<double> adam(online.parameter_count());
  const SetQNetwork<double> before = online;
  const auto stats = learner.update(online, target, adam, batch);
  double loss = 0.0, abs_td = 0.0;
  std::vector<double> dq(size);
  for (int b = 0; b < size; ++b) {
    loss += nn::huber(expected_q[b] - expected_y[b], 1.0) / size;
    abs_td += std::abs(expected_q[b] - expected_y[b]) / size;
    dq[b] = nn::huber_gradient(expected_q[b] - expected_y[b], 1.0) / size;
  }
  EXPECT_NEAR(stats.loss, loss, 1e-12);
  EXPECT_NEAR(stats.mean_abs_td_error, abs_td, 1e-12);
  std::vector<double> gradient(before.parameter_count(), 0.0);
  for (int b = 0; b < size; ++b) {
    nn::SetQTape<double> tape;
    std::vector<double> qb(1);
    nn::SetBatch<double> one(2, 1);
    one.add_set(s[b], g[b]);
    before.forward_chosen(one, 0, 1, std::vector<int>{actions[b]}, tape, qb);
    before.backward_chosen(tape, std::vector<double>{dq[b]}, gradient);
  }
  EXPECT_NEAR(stats.gradient_norm, nn::global_norm<double>(gradient), 1e-12);
  for (std::size_t i = 0; i < gradient.size(); ++i) EXPECT_NEAR(learner.gradient()[i], gradient[i], 1e-12) << i;
  nn::Adam<double> by_hand(before.parameter_count());
  std::vector<double> stepped(before.parameters().begin(), before.parameters().end());
  by_hand.step(stepped, gradient);
  for (std::size_t i = 0; i < gradient.size(); ++i) EXPECT_NEAR(online.parameters()[i], stepped[i], 1e-12) << i;
}

TEST(DoubleQUpdate, RefusesBadTransitions) {
  const SetQConfig config = small_config(Architecture::pooled);
  Rng rng(29);
  SetQNetwork<float> online(config, rng);
  const SetQNetwork<float> target = online;
  nn::Adam<float> adam(online.parameter_count());
  nn::WorkerPool pool(1);
  learn::DoubleQUpdate<float> update({}, pool);
  auto batch = random_transitions<float>(config, 4, 5, rng);
  batch.actions[2] = batch.states.item_count(2);  // outside s
  EXPECT_THROW(update.update(online, target, adam, batch), std::invalid_argument);
  batch = random_transitions<float>(config, 4, 5, rng);
  batch.discounts[1] = -0.5f;
  EXPECT_THROW(update.update(online, target, adam, batch), std::invalid_argument);
  learn::TransitionBatch<float> empty(config.item_features, config.global_features);
  EXPECT_THROW(update.update(online, target, adam, empty), std::invalid_argument);
  learn::DoubleQConfig settings;
  settings.huber_delta = 0.0;
  EXPECT_THROW(learn::DoubleQUpdate<float>(settings, pool), InputError);
}

// DQfD's large-margin loss (Hester et al. 2018, eq. 2) on the demonstrated transitions of a batch:
//   L = (1 / B) sum_b Huber(Q(s_b, a_b) - y_b) + lambda (1 / B) sum_{b demonstrated} J_E(b),
//   J_E(b) = max_i [Q(s_b, i) + l [i != a_b]] - Q(s_b, a_b),
// evaluated here from the network's single-set forwards, y from evaluate() (no gradient flows through y).
// The update's margin loss must equal it, and its gradient the central finite differences of L.
TEST(DoubleQUpdate, MarginLossOfDemonstrationsMatchesItsFormulaAndFiniteDifferences) {
  const SetQConfig config = small_config(Architecture::pooled);
  Rng rng(37);
  SetQNetwork<double> online(config), target(config);
  randomise(online, rng);
  randomise(target, rng);
  auto batch = random_transitions<double>(config, 16, 6, rng);
  const int size = batch.size();
  for (int b = 0; b < size; ++b) {
    batch.demonstrated[static_cast<std::size_t>(b)] = b % 2;
    if (b % 4 != 1) continue;  // half of the demonstrated actions are the network's greedy ones
    const auto q = online.q_values(batch.states.items(b), batch.states.globals(b));
    batch.actions[static_cast<std::size_t>(b)] = static_cast<int>(std::max_element(q.begin(), q.end()) - q.begin());
  }
  learn::DoubleQConfig settings;
  settings.max_gradient_norm = 1e6;  // no clipping: the gradient is the loss's
  settings.margin = 0.01;  // of the order of the Q differences of this random network
  settings.margin_weight = 0.7;
  nn::WorkerPool pool(2);
  learn::DoubleQUpdate<double> update(settings, pool);
  std::vector<double> q_taken(size), y(size);
  std::vector<int> next_actions(size);
  update.evaluate(online, target, batch, q_taken, y, next_actions);

  bool leads = false, trails = false;  // the batch has demonstrated actions both ahead by l and not
  auto loss_of = [&](SetQNetwork<double>& network, double* margin_part) {
    double td = 0.0, margin = 0.0;
    for (int b = 0; b < size; ++b) {
      const auto q = network.q_values(batch.states.items(b), batch.states.globals(b));
      const int a = batch.actions[static_cast<std::size_t>(b)];
      td += nn::huber(q[a] - y[static_cast<std::size_t>(b)], 1.0) / size;
      if (batch.demonstrated[static_cast<std::size_t>(b)] == 0) continue;
      double best = q[a];
      for (std::size_t i = 0; i < q.size(); ++i) {
        if (static_cast<int>(i) != a) best = std::max(best, q[i] + settings.margin);
      }
      margin += (best - q[a]) / size;
      if (q.size() > 1) (best == q[a] ? leads : trails) = true;
    }
    if (margin_part != nullptr) *margin_part = margin;
    return td + settings.margin_weight * margin;
  };
  double expected_margin = 0.0;
  loss_of(online, &expected_margin);
  ASSERT_TRUE(leads && trails) << "the batch does not test both sides of the margin";

  SetQNetwork<double> probe = online;
  nn::Adam<double> adam(online.parameter_count());
  const auto stats = update.update(online, target, adam, batch);
  EXPECT_NEAR(stats.margin_loss, expected_margin, 1e-12);
  const double eps = 1e-6;
  for (std::size_t p = 0; p < probe.parameter_count(); ++p) {
    const double saved = probe.parameters()[p];
    probe.parameters()[p] = saved + eps;
    const double up = loss_of(probe, nullptr);
    probe.parameters()[p] = saved - eps;
    const double down = loss_of(probe, nullptr);
    probe.parameters()[p] = saved;
    EXPECT_NEAR(update.gradient()[p], (up - down) / (2 * eps), 1e-6) << "parameter " << p;
  }

  // With no margin the demonstrated transitions are plain transitions: the same gradient as unmarked.
  learn::DoubleQConfig plain;
  plain.max_gradient_norm = 1e6;
  learn::DoubleQUpdate<double> without(plain, pool), unmarked(plain, pool);
  SetQNetwork<double> a = probe, b = probe;
  nn::Adam<double> adam_a(a.parameter_count()), adam_b(b.parameter_count());
  EXPECT_EQ(without.update(a, target, adam_a, batch).margin_loss, 0.0);
  auto cleared = batch;
  std::fill(cleared.demonstrated.begin(), cleared.demonstrated.end(), 0);
  unmarked.update(b, target, adam_b, cleared);
  for (std::size_t p = 0; p < a.parameter_count(); ++p) EXPECT_EQ(without.gradient()[p], unmarked.gradient()[p]);
}

// A regression of a set function: the reward of taking item a of a set is
//   r = x_a[0] * mean_j x_j[1] + max_j x_j[2] - 0.5 g[0],
// which needs the item, the pooled summary (mean and max) and the globals. With d = 0 the update is a
// regression of Q(s, a) on r; a few hundred steps must cut the loss on held-out transitions.
TEST(DoubleQUpdate, UpdatesLearnASyntheticSetFunction) {
  SetQConfig config;
  config.item_features = 4;
  config.global_features = 2;
  config.encoder_width = 32;
  config.context_width = 32;
  config.scorer_width = 32;
  Rng rng(31);
  auto make_batch = [&](int size) {
    learn::TransitionBatch<float> batch(4, 2);
    for (int b = 0; b < size; ++b) {
      const int m = 1 + static_cast<int>(rng.below(8));
      const auto items = random_items<float>(m, 4, rng);
      const auto globals = random_vector<float>(2, rng);
      const int a = static_cast<int>(rng.below(static_cast<std::uint32_t>(m)));
      const float r = items(a, 0) * items.col(1).mean() + items.col(2).maxCoeff() - 0.5f * globals[0];
      batch.add(items, globals, a, r, 0.0f, nn::RowMatrix<float>(0, 4), globals);
    }
    return batch;
  };
  const auto held_out = make_batch(256);
  SetQNetwork<float> online(config, rng);
  const SetQNetwork<float> target = online;  // unused with d = 0
  nn::AdamConfig adam_config;
  adam_config.learning_rate = 3e-3;
  nn::Adam<float> adam(online.parameter_count(), adam_config);
  nn::WorkerPool pool(2);
  learn::DoubleQUpdate<float> update({}, pool);
  auto held_out_loss = [&] {
    std::vector<float> q(256), y(256);
    std::vector<int> a(256);
    update.evaluate(online, target, held_out, q, y, a);
    double loss = 0.0;
    for (int b = 0; b < 256; ++b) loss += nn::huber(q[b] - y[b], 1.0f) / 256;
    return loss;
  };
  const double initial = held_out_loss();
  for (int step = 0; step < 400; ++step) update.update(online, target, adam, make_batch(32));
  const double trained = held_out_loss();
  RecordProperty("held_out_loss_before", std::to_string(initial));
  RecordProperty("held_out_loss_after", std::to_string(trained));
  EXPECT_LT(trained, 0.25 * initial) << "before " << initial << ", after " << trained;
}

}  // namespace
