// Baseline: SimGrid's own cost for what one decision does in uavsim's simulation, with nothing of uavsim
// in it: the UAV actor sleeps for the flight (this_actor::sleep_for), polls the node (a zero-time
// Semaphore release, as SensorNode::request_upload) and gets its upload from the node's mailbox (Mailbox get; the
// node's daemon actor acquires the semaphore and puts a report of 0 bytes, as SensorNode::run). Same
// platform as uavsim's default (a star zone, one dedicated link per node), same network configuration
// (CM02, no crosstraffic, TCP-gamma 0). One SimGrid engine per process: the benchmark runs it again at
// each call, with the timed loop inside the UAV actor (raw contexts run actors on the calling thread).
//
// This is a yardstick for bench/, not part of uavsim.

#include <benchmark/benchmark.h>
#include <simgrid/s4u.hpp>

#include <memory>
#include <string>
#include <vector>

#include "../allocation_counter.hpp"
#include "floor_engine.hpp"

namespace sg4 = simgrid::s4u;

namespace {

constexpr int kNodes = 6;

struct Report {
  int node = 0;
  double residual_j = 0.0;
};

struct Field {
  std::unique_ptr<sg4::Engine> engine;
  sg4::Host* uav = nullptr;
  std::vector<sg4::Host*> nodes;
};

Field& field() {
  static Field f = [] {
    Field built;
    built.engine = uavsim::bench::floor_engine("simgrid_floor");
    auto* zone = sg4::create_star_zone("field");
    built.uav = zone->create_host("uav", 1e9);
    for (int i = 1; i <= kNodes; ++i) {
      sg4::Host* host = zone->create_host("node-" + std::to_string(i), 1e9);
      sg4::Link* link = zone->create_link("radio-" + std::to_string(i), 250000.0 / 8.0)->set_latency(0)->seal();
      zone->add_route(host->get_netpoint(), nullptr, nullptr, nullptr, {sg4::LinkInRoute(link)}, true);
      built.nodes.push_back(host);
    }
    zone->seal();
    return built;
  }();
  return f;
}

void BM_SimGridFloor(benchmark::State& state) {
  Field& f = field();
  std::vector<sg4::SemaphorePtr> polls;
  std::vector<sg4::Mailbox*> uplinks;
  std::vector<Report> reports(kNodes);
  for (int i = 0; i < kNodes; ++i) {
    polls.push_back(sg4::Semaphore::create(0));
    uplinks.push_back(sg4::Mailbox::by_name(f.nodes[i]->get_name() + "/uplink"));
    sg4::Actor::create(f.nodes[i]->get_name(), f.nodes[i], [&, i] {
      sg4::Actor::self()->daemonize();
      for (;;) {
        polls[i]->acquire();
        reports[i] = {i, sg4::Engine::get_clock()};
        uplinks[i]->put(&reports[i], 0);
      }
    });
  }
  std::uint64_t allocations = 0;
  sg4::Actor::create("uav", f.uav, [&] {
    const auto before = uavsim::bench::allocations();
    int node = 0;
    for (auto _ : state) {
      sg4::this_actor::sleep_for(10.0 + node);  // the flight
      polls[node]->release();                   // the poll
      const auto* report = uplinks[node]->get<Report>();  // the upload
      benchmark::DoNotOptimize(report);
      node = node + 1 == kNodes ? 0 : node + 1;
    }
    allocations = uavsim::bench::allocations().count - before.count;
  });
  f.engine->run();
  state.counters["decisions_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["time_per_decision"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_decision"] = static_cast<double>(allocations) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_SimGridFloor)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
