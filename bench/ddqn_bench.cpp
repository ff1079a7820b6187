// The Double DQN training step of uavsim_nn, and the acting forward pass, against the same network in
// PyTorch (bench/baselines/ddqn_torch.py). The network is the default set Q-network (pooled, H = C = S = 64)
// on F = 10 item features and G = 6 global features, in float. A step is one DoubleQUpdate on a batch of
// 64 transitions whose states have n items (n = 20, and n = 100) and whose next states have n - 1 (the
// served node gone), every 16th transition terminal (an empty next state, d = 0).
//
//   bench_ddqn [Google Benchmark flags]         the benchmarks
//   bench_ddqn --write-torch-inputs=DIR         writes DIR/ddqn_n{20,100}.{json,bin}: the initial weights,
//                                               the 32 batches that both sides cycle through, the settings,
//                                               and the losses of the first updates for PyTorch to match
//
// Both sides time the same steps: kWarmupSteps, then kRepetitions runs of steps_per_repetition(n) steps;
// each side's median run is its figure (scripts/bench --ddqn).

#include <benchmark/benchmark.h>

#include <cstdio>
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

namespace {

using namespace uavsim;

constexpr int kItemFeatures = 10;
constexpr int kGlobalFeatures = 6;
constexpr int kBatchSize = 64;
constexpr int kBatchCount = 32;  // cycled
constexpr int kWarmupSteps = 20;
constexpr int kRepetitions = 5;
constexpr int kCheckedSteps = 5;  // losses PyTorch must reproduce before it is timed
constexpr double kGamma = 0.95;
constexpr std::uint64_t kSeed = 2024;

int steps_per_repetition(int n) { return n <= 20 ? 200 : 50; }

nn::SetQConfig network_config(nn::Architecture architecture = nn::Architecture::pooled) {
  nn::SetQConfig config;
  config.item_features = kItemFeatures;
  config.global_features = kGlobalFeatures;
  config.architecture = architecture;
  return config;
}

nn::AdamConfig adam_config() {
  nn::AdamConfig config;
  config.learning_rate = 1e-3;
  return config;
}

float uniform(Rng& rng, double low, double high) { return static_cast<float>(low + (high - low) * rng.uniform01()); }

// kBatchCount batches of transitions over sets of n items: s' is s without the taken item, its features moved
// a little (time has passed), with new globals.
std::vector<learn::TransitionBatch<float>> make_batches(int n) {
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-batches-" + std::to_string(n));
  std::vector<learn::TransitionBatch<float>> batches;
  std::vector<float> items(static_cast<std::size_t>(n) * kItemFeatures), next, globals(kGlobalFeatures),
      next_globals(kGlobalFeatures);
  for (int k = 0; k < kBatchCount; ++k) {
    learn::TransitionBatch<float>& batch = batches.emplace_back(kItemFeatures, kGlobalFeatures);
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
          for (int j = 0; j < kItemFeatures; ++j) {
            next.push_back(items[static_cast<std::size_t>(i * kItemFeatures + j)] + uniform(rng, -0.05, 0.05));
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

nn::SetQNetwork<float> initial_network(nn::Architecture architecture = nn::Architecture::pooled) {
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-weights");
  return nn::SetQNetwork<float>(network_config(architecture), rng);
}

// One training run's state: online and target networks, Adam, the update on its pool.
struct Trainer {
  Trainer(int threads, nn::Architecture architecture = nn::Architecture::pooled)
      : online(initial_network(architecture)), target(online), adam(online.parameter_count(), adam_config()),
        pool(threads), update(learn::DoubleQConfig{}, pool) {}
  learn::UpdateStats step(const learn::TransitionBatch<float>& batch) { return update.update(online, target, adam, batch); }

  nn::SetQNetwork<float> online;
  nn::SetQNetwork<float> target;
  nn::Adam<float> adam;
  nn::WorkerPool pool;
  learn::DoubleQUpdate<float> update;
};

// The training step: args n, workers (the pool's threads).
void BM_DdqnUpdate(benchmark::State& state, nn::Architecture architecture) {
  const int n = static_cast<int>(state.range(0));
  const auto batches = make_batches(n);
  Trainer trainer(static_cast<int>(state.range(1)), architecture);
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

// Every (architecture, n, workers) case with its own step count: a repetition times the same steps as
// the Python side's.
void register_update(const char* name, nn::Architecture architecture, int n, int workers) {
  benchmark::RegisterBenchmark(name, [architecture](benchmark::State& state) { BM_DdqnUpdate(state, architecture); })
      ->ArgNames({"n", "workers"})
      ->Args({n, workers})
      ->Iterations(steps_per_repetition(n))
      ->Repetitions(kRepetitions)
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}

// The acting forward pass: the Q-values of one set of n items and their argmax, one decision.
void BM_ActingForward(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  nn::SetQNetwork<float> network = initial_network(static_cast<nn::Architecture>(state.range(1)));
  Rng rng = Rng::for_stream(kSeed, "ddqn-bench-acting");
  nn::RowMatrix<float> items(n, kItemFeatures);
  nn::Vector<float> globals(kGlobalFeatures);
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
BENCHMARK(BM_ActingForward)->ArgNames({"n", "attention"})->Args({100, 0})->Args({20, 0})->Args({100, 1})
    ->Unit(benchmark::kMicrosecond);

// ---- the files for PyTorch ----------------------------------------------------------------------------

struct BinaryWriter {
  std::string manifest;  // JSON list of {name, dtype, offset, count}
  std::vector<char> bytes;
  template <typename T>
  void add(const std::string& name, const T* data, std::size_t count) {
    const char* dtype = std::is_same_v<T, float> ? "float32" : "int32";
    manifest += std::string(manifest.empty() ? "" : ",\n    ") + "{\"name\": \"" + name + "\", \"dtype\": \"" + dtype +
                "\", \"offset\": " + std::to_string(bytes.size()) + ", \"count\": " + std::to_string(count) + "}";
    const auto* begin = reinterpret_cast<const char*>(data);
    bytes.insert(bytes.end(), begin, begin + count * sizeof(T));
  }
};

void write_torch_inputs(const std::string& directory, int n) {
  const auto batches = make_batches(n);
  const nn::SetQNetwork<float> network = initial_network();
  BinaryWriter binary;
  binary.add("parameters", network.parameters().data(), network.parameter_count());
  for (int k = 0; k < kBatchCount; ++k) {
    const auto& batch = batches[static_cast<std::size_t>(k)];
    const std::string prefix = "batch" + std::to_string(k) + ".";
    for (const auto* sets : {&batch.states, &batch.next_states}) {
      const std::string which = prefix + (sets == &batch.states ? "state." : "next.");
      binary.add(which + "offsets", sets->offsets().data(), sets->offsets().size());
      binary.add(which + "items", sets->items_data(),
                 static_cast<std::size_t>(sets->item_count()) * static_cast<std::size_t>(kItemFeatures));
      binary.add(which + "globals", sets->globals_data(), static_cast<std::size_t>(kBatchSize) * kGlobalFeatures);
    }
    binary.add(prefix + "actions", batch.actions.data(), batch.actions.size());
    binary.add(prefix + "rewards", batch.rewards.data(), batch.rewards.size());
    binary.add(prefix + "discounts", batch.discounts.data(), batch.discounts.size());
  }
  // The losses of the first updates, for the Python side to reproduce before it is timed.
  Trainer trainer(2);
  std::string losses;
  for (int k = 0; k < kCheckedSteps; ++k) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", trainer.step(batches[static_cast<std::size_t>(k)]).loss);
    losses += std::string(k == 0 ? "" : ", ") + text;
  }
  std::string blocks;
  for (const auto& block : network.parameter_blocks()) {
    blocks += std::string(blocks.empty() ? "" : ",\n    ") + "{\"name\": \"" + block.name + "\", \"rows\": " +
              std::to_string(block.rows) + ", \"cols\": " + std::to_string(block.cols) + ", \"offset\": " +
              std::to_string(block.offset) + "}";
  }
  const nn::SetQConfig config = network.config();
  const learn::DoubleQConfig update;
  const nn::AdamConfig adam = adam_config();
  const std::string stem = directory + "/ddqn_n" + std::to_string(n);
  std::ofstream(stem + ".bin", std::ios::binary).write(binary.bytes.data(), static_cast<std::streamsize>(binary.bytes.size()));
  std::ofstream json(stem + ".json");
  json << "{\n  \"n\": " << n << ", \"batch_size\": " << kBatchSize << ", \"batch_count\": " << kBatchCount
       << ",\n  \"item_features\": " << config.item_features << ", \"global_features\": " << config.global_features
       << ", \"encoder_width\": " << config.encoder_width << ", \"context_width\": " << config.context_width
       << ", \"scorer_width\": " << config.scorer_width << ",\n  \"learning_rate\": " << adam.learning_rate
       << ", \"beta1\": " << adam.beta1 << ", \"beta2\": " << adam.beta2 << ", \"epsilon\": " << adam.epsilon
       << ", \"huber_delta\": " << update.huber_delta << ", \"max_gradient_norm\": " << update.max_gradient_norm
       << ",\n  \"warmup_steps\": " << kWarmupSteps << ", \"repetitions\": " << kRepetitions
       << ", \"steps_per_repetition\": " << steps_per_repetition(n) << ",\n  \"first_losses\": [" << losses
       << "],\n  \"blocks\": [\n    " << blocks << "],\n  \"arrays\": [\n    " << binary.manifest << "]\n}\n";
  if (!json) throw std::runtime_error("cannot write " + stem + ".json");
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--write-torch-inputs=", 21) == 0) {
      for (int n : {20, 100}) write_torch_inputs(argv[i] + 21, n);
      return 0;
    }
  }
  for (int n : {20, 100}) {
    for (int workers : {2, 1}) register_update("BM_DdqnUpdate/pooled", nn::Architecture::pooled, n, workers);
  }
  register_update("BM_DdqnUpdate/attention", nn::Architecture::attention, 20, 2);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
