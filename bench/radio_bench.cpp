// The random channel's cost in the simulation (scripts/bench --radio): uavsim training double-q in SimGrid
// under Rayleigh block fading (the node's link changes bandwidth every coherence_s), against a bare SimGrid
// program that makes the same activities: as many uploads of the same bytes, each over the same number of
// bandwidth changes, with a flight (sleep) between them. One SimGrid engine per process, so each mode is
// its own run of this binary:
//
//   bench_radio --mode=uavsim [--episodes=N] [--coherence_s=C]   prints: uploads U blocks K wall_s W
//   bench_radio --mode=floor --uploads=U --blocks=K               prints: wall_s W changes C
//
// K is the uploads' bandwidth changes in all (from uavsim's measured hover time over the block length). The
// floor prints the changes it made as well: SimGrid keeps its first upload at its first block's bandwidth
// (seen here, not understood), so it makes more changes than asked, and scripts/bench compares the cost per
// bandwidth change rather than the totals.

#include <simgrid/s4u.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/simulation.hpp"

namespace sg4 = simgrid::s4u;

namespace {

std::string flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(prefix, 0) == 0) return a.substr(prefix.size());
  }
  return fallback;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_uavsim(int episodes, double coherence_s) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  const uavsim::Scenario scenario = uavsim::read_scenario(
      file, "paper-scenario1.ini",
      {"policy=double-q", "training.episodes=" + std::to_string(episodes), "training.epsilon_hold=0",
       "training.epsilon_zero=" + std::to_string(episodes), "nodes.data_bytes=200000", "radio.model=a2g",
       "radio.bandwidth_hz=200000", "radio.fading=rayleigh", "radio.coherence_s=" + std::to_string(coherence_s)});
  uavsim::Simulation simulation(scenario, {"--log=root.thres:critical"});
  const auto start = std::chrono::steady_clock::now();
  const uavsim::Recorder& recorder = simulation.run();
  const double wall_s = seconds_since(start);
  const uavsim::PolicyRecord& record = recorder.policies().front();
  double hover_s = 0.0;
  long uploads = 0;
  auto add = [&](const uavsim::EpisodeTotals& t) {
    hover_s += t.duration_s - t.distance_m / scenario.uav.speed_mps;
    uploads += t.decisions;
  };
  for (const uavsim::EpisodeRow& row : record.episodes) add(row.totals);
  add(record.evaluation.totals);
  std::printf("uploads %ld blocks %ld wall_s %.6f\n", uploads, std::lround(hover_s / coherence_s), wall_s);
  return 0;
}

int run_floor(int argc, char** argv, long uploads, long blocks) {
  (void)argc;
  // uavsim's network configuration (Simulation::default_simgrid_args), given as uavsim gives it.
  std::vector<std::string> args{argv[0], "--cfg=network/model:CM02", "--cfg=network/crosstraffic:0",
                                "--cfg=network/TCP-gamma:0", "--log=root.thres:critical"};
  std::vector<char*> raw;
  for (std::string& a : args) raw.push_back(a.data());
  raw.push_back(nullptr);
  int raw_count = static_cast<int>(args.size());
  sg4::Engine engine(&raw_count, raw.data());
  auto* zone = sg4::create_star_zone("field");
  sg4::Host* uav = zone->create_host("uav", 1e9);
  sg4::Host* node = zone->create_host("node", 1e9);
  sg4::Link* link = zone->create_link("radio", 1e5)->seal();
  zone->add_route(node->get_netpoint(), nullptr, nullptr, nullptr, {sg4::LinkInRoute(link)}, true);
  zone->seal();
  sg4::Mailbox* uplink = sg4::Mailbox::by_name("uplink");
  sg4::SemaphorePtr poll = sg4::Semaphore::create(0);
  const double coherence_s = 0.01;
  const long per_upload = std::max(1L, blocks / std::max(1L, uploads));
  const std::uint64_t bytes = 200000;
  static int payload = 0;
  long changes = 0;
  // The node: on each poll, an upload whose bandwidth changes every block, as SensorNode::send does.
  sg4::Actor::create("node", node, [&] {
    sg4::Actor::self()->daemonize();
    std::mt19937_64 engine64(1);
    std::exponential_distribution<double> gain(1.0);
    const double mean_bytes_per_s = static_cast<double>(bytes) / (static_cast<double>(per_upload) * coherence_s);
    for (;;) {
      poll->acquire();
      const double start_s = sg4::Engine::get_clock();
      link->set_bandwidth(mean_bytes_per_s * gain(engine64));
      const sg4::CommPtr comm = uplink->put_async(&payload, bytes);
      const std::vector<sg4::CommPtr> comms{comm};
      for (long block = 1;; ++block) {
        if (sg4::Comm::wait_any_for(comms, start_s + static_cast<double>(block) * coherence_s - sg4::Engine::get_clock()) == 0) break;
        link->set_bandwidth(mean_bytes_per_s * gain(engine64));
        ++changes;
      }
    }
  });
  sg4::Actor::create("uav", uav, [&] {
    for (long u = 0; u < uploads; ++u) {
      sg4::this_actor::sleep_for(10.0);  // the flight
      poll->release();
      uplink->get<int>();
    }
  });
  const auto start = std::chrono::steady_clock::now();
  engine.run();
  std::printf("wall_s %.6f changes %ld\n", seconds_since(start), changes);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = flag(argc, argv, "mode", "");
  if (mode == "uavsim") return run_uavsim(std::stoi(flag(argc, argv, "episodes", "300")), std::stod(flag(argc, argv, "coherence_s", "0.01")));
  if (mode == "floor") {
    return run_floor(argc, argv, std::stol(flag(argc, argv, "uploads", "0")), std::stol(flag(argc, argv, "blocks", "0")));
  }
  std::fprintf(stderr, "usage: bench_radio --mode=uavsim [--episodes=N] | --mode=floor --uploads=U --blocks=K\n");
  return 2;
}
