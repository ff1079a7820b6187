// The Double DQN training step of uavsim_nn, and the acting forward pass, against the same network in
// PyTorch (bench/baselines/ddqn_torch.py), on two networks in float:
//   shipped   the network of the shipped model (models/ddqn.json): attention, H = C = S = 32, on the ddqn
//             policy's F = 12 node features and G = 6 state features (scripts/bench --ddqn checks these
//             against the model file);
//   pooled    the library's default set Q-network (pooled, H = C = S = 64) on F = 10 and G = 6.
// A step is one DoubleQUpdate on a batch of 64 transitions whose states have n items (n = 20, and n = 100)
// and whose next states have n - 1 (the served node gone), every 16th transition terminal (an empty next
// state, d = 0).
//
//   bench_ddqn [Google Benchmark flags]         the benchmarks
//   bench_ddqn --write-torch-inputs=DIR         writes DIR/ddqn_{shipped,pooled}_n{20,100}.{json,bin}: the
//                                               initial weights, the 32 batches that both sides cycle
//                                               through, the settings, and the losses of the first updates
//                                               for PyTorch to match
//
// Both sides time the same steps: kWarmupSteps, then kRepetitions runs of steps_per_repetition(n) steps;
// each side's median run is its figure (scripts/bench --ddqn).

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "allocation_counter.hpp"
#include "uavsim/common/rng.hpp"
#include "uavsim/learn/double_q_update.hpp"
#include "uavsim/nn/optim.hpp"
#include "uavsim/nn/set_q_network.hpp"
#include "uavsim/policy/ddqn/features.hpp"

namespace {

using namespace uavsim;

constexpr int kBatchSize = 64;
constexpr int kBatchCount = 32;  // cycled
constexpr int kWarmupSteps = 20;
constexpr int kRepetitions = 5;
constexpr int kCheckedSteps = 5;  // losses PyTorch must reproduce before it is timed
constexpr double kGamma = 0.95;
constexpr std::uint64_t kSeed = 2024;

int steps_per_repetition(int n) { return n <= 20 ? 200 : 50; }

struct BenchNetwork {
  const char* name;
  nn::SetQConfig config;
};

BenchNetwork shipped_network() {
  nn::SetQConfig config;
  config.item_features = DdqnFeatures::kNodeFeatures;
  config.global_features = DdqnFeatures::kStateFeatures;
  config.encoder_width = config.context_width = config.scorer_width = 32;
  config.architecture = nn::Architecture::attention;
  return {"shipped", config};
}

BenchNetwork pooled_network() {
  nn::SetQConfig config;
  config.item_features = 10;
  config.global_features = 6;
  return {"pooled", config};
}

nn::AdamConfig adam_config() {
  nn::AdamConfig config;
  config.learning_rate = 1e-3;
  return config;
}

float uniform(Rng& rng, double low, double high) { return static_cast<float>(low + (high - low) * rng.uniform01()); }

// kBatchCount batches of transitions over sets of n items: s' is s without the taken item, its features moved
// a little (time has passed), with new globals.
std::vector<learn::TransitionBatch<float>> make_batches(const nn::SetQConfig& config, int n) {
  const int item_features = config.item_features, global_features = config.global_features;
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-batches-" + std::to_string(n));
  std::vector<learn::TransitionBatch<float>> batches;
  std::vector<float> items(static_cast<std::size_t>(n) * item_features), next, globals(global_features),
      next_globals(global_features);
  for (int k = 0; k < kBatchCount; ++k) {
    learn::TransitionBatch<float>& batch = batches.emplace_back(item_features, global_features);
    batch.states.reserve(kBatchSize, kBatchSize * n);
    batch.next_states.reserve(kBatchSize, kBatchSize * n);
    for (int b = 0; b < kBatchSize; ++b) {
      for (float& x : items) x = uniform(rng, -1, 1);
      for (float& x : globals) x = uniform(rng, -1, 1);
      for (float& x : next_globals) x = uniform(rng, -1, 1);
      const int action = static_cast<int>(rng.below(static_cast<std::uint32_t>(n)));
      const bool terminal = b % 16 == 15;
      next.clear();
      if (!terminal) {
        for (int i = 0; i < n; ++i) {
          if (i == action) continue;
          for (int j = 0; j < item_features; ++j) {
            next.push_back(items[static_cast<std::size_t>(i * item_features + j)] + uniform(rng, -0.05, 0.05));
          }
        }
      }
      batch.states.add_set(std::span<const float>(items), globals);
      batch.next_states.add_set(std::span<const float>(next), next_globals);
      batch.actions.push_back(action);
      batch.rewards.push_back(uniform(rng, -1, 1));
      batch.discounts.push_back(terminal ? 0.0f : static_cast<float>(kGamma));
      batch.demonstrated.push_back(0);
    }
  }
  return batches;
}

nn::SetQNetwork<float> initial_network(const nn::SetQConfig& config) {
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-weights");
  return nn::SetQNetwork<float>(config, rng);
}

// One training run's state: online and target networks, Adam, the update on its pool.
struct Trainer {
  Trainer(int threads, const nn::SetQConfig& config)
      : online(initial_network(config)), target(online), adam(online.parameter_count(), adam_config()),
        pool(threads), update(learn::DoubleQConfig{}, pool) {}
  learn::UpdateStats step(const learn::TransitionBatch<float>& batch) { return update.update(online, target, adam, batch); }

  nn::SetQNetwork<float> online;
  nn::SetQNetwork<float> target;
  nn::Adam<float> adam;
  nn::WorkerPool pool;
  learn::DoubleQUpdate<float> update;
};

// The training step: args n, workers (the pool's threads).
void BM_DdqnUpdate(benchmark::State& state, const nn::SetQConfig& config) {
  const int n = static_cast<int>(state.range(0));
  const auto batches = make_batches(config, n);
  Trainer trainer(static_cast<int>(state.range(1)), config);
  int next = 0;
  // Warm-up; its second half counts the library's allocations per step (none once warm), apart from
  // the benchmark library's own.
  for (int i = 0; i < kWarmupSteps / 2; ++i) trainer.step(batches[static_cast<std::size_t>(next++ % kBatchCount)]);
  const auto before = bench::allocations();
  for (int i = kWarmupSteps / 2; i < kWarmupSteps; ++i) {
    trainer.step(batches[static_cast<std::size_t>(next++ % kBatchCount)]);
  }
  const auto allocations = static_cast<double>(bench::allocations().count - before.count) / (kWarmupSteps / 2);
  double loss = 0.0;
  for (auto _ : state) loss += trainer.step(batches[static_cast<std::size_t>(next++ % kBatchCount)]).loss;
  benchmark::DoNotOptimize(loss);
  state.counters["steps_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["allocs_per_step"] = allocations;
}

// Every (network, n, workers) case with its own step count: a repetition times the same steps as the
// Python side's.
void register_update(const BenchNetwork& network, int n, int workers) {
  const nn::SetQConfig config = network.config;
  benchmark::RegisterBenchmark((std::string("BM_DdqnUpdate/") + network.name).c_str(),
                               [config](benchmark::State& state) { BM_DdqnUpdate(state, config); })
      ->ArgNames({"n", "workers"})
      ->Args({n, workers})
      ->Iterations(steps_per_repetition(n))
      ->Repetitions(kRepetitions)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}

// The acting forward pass: the Q-values of one set of n items and their argmax, one decision.
void BM_ActingForward(benchmark::State& state, const nn::SetQConfig& config) {
  const int n = static_cast<int>(state.range(0));
  nn::SetQNetwork<float> network = initial_network(config);
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-acting");
  nn::RowMatrix<float> items(n, config.item_features);
  nn::Vector<float> globals(config.global_features);
  for (int i = 0; i < items.size(); ++i) items.data()[i] = uniform(rng, -1, 1);
  for (int i = 0; i < globals.size(); ++i) globals[i] = uniform(rng, -1, 1);
  network.q_values(items, globals);  // warm: the scratch memory is allocated once
  const auto before = bench::allocations();
  for (int i = 0; i < 10; ++i) benchmark::DoNotOptimize(network.q_values(items, globals).data());
  const auto allocations = static_cast<double>(bench::allocations().count - before.count) / 10;
  for (auto _ : state) {
    const auto q = network.q_values(items, globals);
    int best = 0;
    for (int i = 1; i < n; ++i) best = q[static_cast<std::size_t>(i)] > q[static_cast<std::size_t>(best)] ? i : best;
    benchmark::DoNotOptimize(best);
  }
  state.counters["time_per_decision"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_decision"] = allocations;
}
void register_acting(const BenchNetwork& network) {
  const nn::SetQConfig config = network.config;
  benchmark::RegisterBenchmark((std::string("BM_ActingForward/") + network.name).c_str(),
                               [config](benchmark::State& state) { BM_ActingForward(state, config); })
      ->ArgNames({"n"})
      ->Arg(20)
      ->Arg(100)
      ->Unit(benchmark::kMicrosecond);
}

// ---- the files for PyTorch ----------------------------------------------------------------------------

struct BinaryWriter {
  nlohmann::json manifest = nlohmann::json::array();  // {name, dtype, offset, count} per array
  std::vector<char> bytes;
  template <typename T>
  void add(const std::string& name, const T* data, std::size_t count) {
    const char* dtype = std::is_same_v<T, float> ? "float32" : "int32";
    manifest.push_back({{"name", name}, {"dtype", dtype}, {"offset", bytes.size()}, {"count", count}});
    const auto* begin = reinterpret_cast<const char*>(data);
    bytes.insert(bytes.end(), begin, begin + count * sizeof(T));
  }
};

void write_torch_inputs(const std::string& directory, const BenchNetwork& bench_network, int n) {
  const nn::SetQConfig& config = bench_network.config;
  const auto batches = make_batches(config, n);
  const nn::SetQNetwork<float> network = initial_network(config);
  BinaryWriter binary;
  binary.add("parameters", network.parameters().data(), network.parameter_count());
  for (int k = 0; k < kBatchCount; ++k) {
    const auto& batch = batches[static_cast<std::size_t>(k)];
    const std::string prefix = "batch" + std::to_string(k) + ".";
    for (const auto* sets : {&batch.states, &batch.next_states}) {
      const std::string which = prefix + (sets == &batch.states ? "state." : "next.");
      binary.add(which + "offsets", sets->offsets().data(), sets->offsets().size());
      binary.add(which + "items", sets->items_data(),
                 static_cast<std::size_t>(sets->item_count()) * static_cast<std::size_t>(config.item_features));
      binary.add(which + "globals", sets->globals_data(), static_cast<std::size_t>(kBatchSize * config.global_features));
    }
    binary.add(prefix + "actions", batch.actions.data(), batch.actions.size());
    binary.add(prefix + "rewards", batch.rewards.data(), batch.rewards.size());
    binary.add(prefix + "discounts", batch.discounts.data(), batch.discounts.size());
  }
  // The losses of the first updates, for the Python side to reproduce before it is timed.
  Trainer trainer(2, config);
  nlohmann::json losses = nlohmann::json::array();
  for (int k = 0; k < kCheckedSteps; ++k) losses.push_back(trainer.step(batches[static_cast<std::size_t>(k)]).loss);
  nlohmann::json blocks = nlohmann::json::array();
  for (const auto& block : network.parameter_blocks()) {
    blocks.push_back({{"name", block.name}, {"rows", block.rows}, {"cols", block.cols}, {"offset", block.offset}});
  }
  const learn::DoubleQConfig update;
  const nn::AdamConfig adam = adam_config();
  const nlohmann::json settings = {
      {"network", bench_network.name}, {"architecture", std::string(nn::to_string(config.architecture))}, {"n", n},
      {"batch_size", kBatchSize}, {"batch_count", kBatchCount}, {"item_features", config.item_features},
      {"global_features", config.global_features}, {"encoder_width", config.encoder_width},
      {"context_width", config.context_width}, {"scorer_width", config.scorer_width},
      {"parameter_count", network.parameter_count()}, {"learning_rate", adam.learning_rate}, {"beta1", adam.beta1},
      {"beta2", adam.beta2}, {"epsilon", adam.epsilon}, {"huber_delta", update.huber_delta},
      {"max_gradient_norm", update.max_gradient_norm}, {"warmup_steps", kWarmupSteps}, {"repetitions", kRepetitions},
      {"steps_per_repetition", steps_per_repetition(n)}, {"first_losses", losses}, {"blocks", blocks},
      {"arrays", binary.manifest}};
  const std::string stem = directory + "/ddqn_" + bench_network.name + "_n" + std::to_string(n);
  std::ofstream(stem + ".bin", std::ios::binary).write(binary.bytes.data(), static_cast<std::streamsize>(binary.bytes.size()));
  std::ofstream json(stem + ".json");
  json << settings.dump(2) << '\n';
  if (!json) throw std::runtime_error("cannot write " + stem + ".json");
}

}  // namespace

int main(int argc, char** argv) {
  const BenchNetwork networks[] = {shipped_network(), pooled_network()};
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write-torch-inputs=", 21) == 0) {
      for (const BenchNetwork& network : networks) {
        for (int n : {20, 100}) write_torch_inputs(argv[i] + 21, network, n);
      }
      return 0;
    }
  }
  for (const BenchNetwork& network : networks) {
    for (int n : {20, 100}) {
      for (int workers : {2, 1}) register_update(network, n, workers);
    }
    register_acting(network);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
