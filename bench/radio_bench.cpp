// The random channel's cost in the simulation (scripts/bench --radio): uavsim training double-q in SimGrid
// under Rayleigh block fading (the node's link changes bandwidth every coherence_s), against a bare SimGrid
// program that makes the same activities: as many uploads, over as many bandwidth changes in all, with a
// flight (sleep) between them. One SimGrid engine per process, so each mode is its own run of this binary:
//
//   bench_radio --mode=uavsim [--episodes=N] [--coherence_s=C]   prints: uploads U changes K wall_s W
//   bench_radio --mode=floor --uploads=U --changes=K              prints: uploads U changes K wall_s W
//
// Both count the bandwidth changes SimGrid saw (s4u::Link::on_bandwidth_change), so scripts/bench checks
// that the floor made uavsim's and compares the totals. Both start each upload as SensorNode::send does:
// SimGrid 3.32 bounds a transfer by its route's bandwidth when it starts (with no latency, for good), so the
// link is wide open at that instant and set to the first block's rate right after (two changes).

#include <simgrid/s4u.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "uavsim/scenario/scenario_reader.hpp"
#include "uavsim/sim/sensor_node.hpp"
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

long changes = 0;  // every bandwidth change of every link, as SimGrid signals it

void count_changes() {
  sg4::Link::on_bandwidth_change_cb([](const sg4::Link&) { ++changes; });
}

int run_uavsim(int episodes, double coherence_s) {
  std::ifstream file(UAVSIM_SOURCE_DIR "/scenarios/paper-scenario1.ini");
  const uavsim::Scenario scenario = uavsim::read_scenario(
      file, "paper-scenario1.ini",
      {"policy=double-q", "training.episodes=" + std::to_string(episodes), "training.epsilon_hold=0",
       "training.epsilon_zero=" + std::to_string(episodes), "nodes.data_bytes=200000", "radio.model=a2g",
       "radio.bandwidth_hz=200000", "radio.fading=rayleigh", "radio.coherence_s=" + std::to_string(coherence_s)});
  uavsim::Simulation simulation(scenario, {"--log=root.thres:critical"});
  count_changes();
  const auto start = std::chrono::steady_clock::now();
  const uavsim::Recorder& recorder = simulation.run();
  const double wall_s = seconds_since(start);
  const uavsim::PolicyRecord& record = recorder.policies().front();
  long uploads = 0;
  for (const uavsim::EpisodeRow& row : record.episodes) uploads += row.totals.decisions;
  uploads += record.evaluation.totals.decisions;
  std::printf("uploads %ld changes %ld wall_s %.6f\n", uploads, changes, wall_s);
  return 0;
}

// Upload u of U makes its share of the K changes (K / U, one more for the first K mod U): the open link and
// the first block's rate at its start, then one at each later block's start; its bytes are what its blocks
// carry, less half of the last block's, so that it ends inside its last block.
int run_floor(char* argv0, long uploads, long changes_asked) {
  // uavsim's network configuration (Simulation::default_simgrid_args), given as uavsim gives it.
  std::vector<std::string> args{argv0, "--cfg=network/model:CM02", "--cfg=network/crosstraffic:0",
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
  count_changes();
  sg4::Mailbox* uplink = sg4::Mailbox::by_name("uplink");
  sg4::SemaphorePtr poll = sg4::Semaphore::create(0);
  const double coherence_s = 0.01;
  const double mean_bytes_per_s = 2.5e5;
  static int payload = 0;
  // The node: on each poll, an upload whose bandwidth changes every block, as SensorNode::send does.
  sg4::Actor::create("node", node, [&] {
    sg4::Actor::self()->daemonize();
    std::mt19937_64 engine64(1);
    std::exponential_distribution<double> gain(1.0);
    std::vector<double> block_bytes_per_s;
    for (long u = 0;; ++u) {
      poll->acquire();
      const long blocks = std::max(1L, changes_asked / uploads + (u < changes_asked % uploads ? 1 : 0) - 1);
      block_bytes_per_s.clear();
      double bytes = 0.0;
      for (long b = 0; b < blocks; ++b) {
        block_bytes_per_s.push_back(mean_bytes_per_s * (0.05 + gain(engine64)));  // not too slow a block
        bytes += block_bytes_per_s.back() * coherence_s * (b + 1 < blocks ? 1.0 : 0.5);
      }
      const double start_s = sg4::Engine::get_clock();
      link->set_bandwidth(uavsim::kOpenLinkBytesPerS);
      const sg4::CommPtr comm = uplink->put_async(&payload, static_cast<std::uint64_t>(bytes));
      link->set_bandwidth(block_bytes_per_s[0]);
      const std::vector<sg4::CommPtr> comms{comm};
      for (long block = 1;; ++block) {
        if (sg4::Comm::wait_any_for(comms, start_s + static_cast<double>(block) * coherence_s - sg4::Engine::get_clock()) == 0) break;
        link->set_bandwidth(block_bytes_per_s.at(static_cast<std::size_t>(block)));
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
  std::printf("uploads %ld changes %ld wall_s %.6f\n", uploads, changes, seconds_since(start));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = flag(argc, argv, "mode", "");
  if (mode == "uavsim") return run_uavsim(std::stoi(flag(argc, argv, "episodes", "300")), std::stod(flag(argc, argv, "coherence_s", "0.01")));
  if (mode == "floor") {
    const long uploads = std::stol(flag(argc, argv, "uploads", "0")), asked = std::stol(flag(argc, argv, "changes", "0"));
    if (uploads < 1 || asked < 2 * uploads) {
      std::fprintf(stderr, "bench_radio: --uploads must be >= 1 and --changes >= 2 x uploads\n");
      return 2;
    }
    return run_floor(argv[0], uploads, asked);
  }
  std::fprintf(stderr, "usage: bench_radio --mode=uavsim [--episodes=N] | --mode=floor --uploads=U --changes=K\n");
  return 2;
}
