// Baseline: SimGrid's own cost for what a fleet's decisions do in uavsim's simulation, with nothing of uavsim
// in it. K UAV actors on a star zone with 24 node hosts, one dedicated link each (uavsim's platform, CM02,
// no crosstraffic, TCP-gamma 0). Each episode every UAV serves its share of the nodes (UAV k the nodes
// k, k + K, ...): per decision it sleeps for the flight, polls the node (a Semaphore release) and gets the
// node's report from its mailbox (the node's daemon puts 0 bytes), as simgrid_floor.cpp does for one UAV;
// and with K > 1 the UAVs meet at a Barrier twice between episodes, as uavsim's Fleet does (to start
// together from a reset field, and to finish together). `bench_fleet_floor --uavs=K`, one process per K.
//
// This is a yardstick for bench/, not part of uavsim.

#include <benchmark/benchmark.h>
#include <simgrid/s4u.hpp>

#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "../allocation_counter.hpp"
#include "floor_engine.hpp"
#include "../uavs_main.hpp"

namespace sg4 = simgrid::s4u;

namespace {

constexpr int kNodes = 24;
int g_uavs = 1;

struct Report {
  int node = 0;
  double at_s = 0.0;
};

struct Field {
  std::unique_ptr<sg4::Engine> engine;
  std::vector<sg4::Host*> uavs;
  std::vector<sg4::Host*> nodes;
};

Field& field() {
  static Field f = [] {
    Field built;
    built.engine = uavsim::bench::floor_engine("fleet_floor");
    auto* zone = sg4::create_star_zone("field");
    for (int k = 1; k <= g_uavs; ++k) built.uavs.push_back(zone->create_host("uav-" + std::to_string(k), 1e9));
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

void BM_FleetFloor(benchmark::State& state) {
  Field& f = field();
  const int k_uavs = g_uavs;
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
  // One benchmark iteration is one episode of the whole fleet (kNodes decisions), timed in UAV 1's actor
  // (raw contexts run actors on the calling thread); the others follow it episode by episode.
  bool done = false;
  const sg4::BarrierPtr barrier = sg4::Barrier::create(static_cast<unsigned>(k_uavs));
  std::uint64_t allocations = 0;
  auto episode = [&](int uav) {
    for (int node = uav; node < kNodes; node += k_uavs) {
      sg4::this_actor::sleep_for(10.0 + node % 6);  // the flight
      polls[node]->release();                      // the poll
      const auto* report = uplinks[node]->get<Report>();  // the upload
      benchmark::DoNotOptimize(report);
    }
  };
  sg4::Actor::create("uav-1", f.uavs[0], [&] {
    const auto before = uavsim::bench::allocations();
    for (auto _ : state) {
      if (k_uavs > 1) {
        barrier->wait();  // all ready: the field is reset between these two
        barrier->wait();
      }
      episode(0);
      if (k_uavs > 1) barrier->wait();  // all done
    }
    done = true;
    if (k_uavs > 1) barrier->wait();
    allocations = uavsim::bench::allocations().count - before.count;
  });
  for (int k = 1; k < k_uavs; ++k) {
    sg4::Actor::create("uav-" + std::to_string(k + 1), f.uavs[k], [&, k] {
      for (;;) {
        barrier->wait();
        if (done) return;
        barrier->wait();
        episode(k);
        barrier->wait();
      }
    });
  }
  f.engine->run();
  const double all_decisions = static_cast<double>(kNodes) * static_cast<double>(state.iterations());
  state.counters["uavs"] = k_uavs;
  state.counters["decisions_per_s"] = benchmark::Counter(kNodes, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["time_per_decision"] =
      benchmark::Counter(kNodes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["allocs_per_decision"] = static_cast<double>(allocations) / all_decisions;
}
BENCHMARK(BM_FleetFloor)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) { return uavsim::bench::run_benchmarks_with_uavs_option(argc, argv, g_uavs); }
