// A SimGrid simulation of one's own, with uavsim's actors placed in it:
//
// - its own platform: a Wi-Fi zone "field" whose access point is the UAV, the six sensor nodes its
//   stations (three near the UAV's path at 54 Mbit/s, three farther at 18 Mbit/s), and a wired backhaul
//   from the UAV to a ground station in a zone of its own;
// - uavsim's SensorNode actors on the stations, and uavsim's Uav on the access point, choosing with a
//   policy from uavsim's registry (double-q unless told otherwise), trained then evaluated;
// - an actor of its own: the ground station, which receives over the backhaul every report the UAV
//   forwards after each upload (the UAV's upload observer), and tallies what it got.
//
// Usage: embed [POLICY [EPISODES]] [--cfg=... --log=...]   (default: double-q 8000, the paper's schedule)

#include <simgrid/s4u.hpp>

#include <charconv>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "uavsim/model/radio.hpp"
#include "uavsim/policy/registry.hpp"
#include "uavsim/run/training.hpp"
#include "uavsim/sim/sensor_node.hpp"
#include "uavsim/sim/simulation.hpp"
#include "uavsim/sim/uav.hpp"

namespace sg4 = simgrid::s4u;

namespace {

constexpr double kDataBytes = 20000.0;                          // each node's buffer at each visit
constexpr double kWifiRatesBps[] = {54e6, 18e6};                // the two signal levels of the field
constexpr double kBackhaulRateBps = 10e6;                       // UAV -> ground station
constexpr double kBackhaulLatencyS = 0.020;

struct NodePlacement {
  double x_m, y_m;
  int priority;
  int wifi_level;  // index into kWifiRatesBps
};
// The paper's scenario 1 layout (scenarios/paper-scenario1.ini in uavsim's sources).
const NodePlacement kNodes[] = {{275, 125, 1, 1}, {225, 225, 2, 1}, {125, 225, 4, 0},
                                {275, 25, 4, 1},  {75, 175, 1, 0},  {25, 275, 3, 0}};

/// What the UAV forwards to the ground station after each upload.
struct Delivery {
  bool end_of_mission = false;
  int node = 0;
  int episode = 0;
  double bytes = 0.0;
  double residual_j = 0.0;
  double hover_s = 0.0;
};

/// The ground station's actor: receives deliveries until the end of the mission, then reports.
void ground_station(sg4::Mailbox* inbox, int node_count, double predicted_hover_s[]) {
  long deliveries = 0;
  double bytes = 0.0;
  int last_episode = 0;
  double last_s = 0.0;
  std::vector<int> last_round;
  std::vector<long> uploads(node_count, 0);
  std::vector<double> residual_j(node_count, 0.0), hover_s(node_count, 0.0);
  for (;;) {
    std::unique_ptr<Delivery> d(inbox->get<Delivery>());
    if (d->end_of_mission) break;
    ++deliveries;
    bytes += d->bytes;
    ++uploads[d->node];
    residual_j[d->node] = d->residual_j;
    hover_s[d->node] += d->hover_s;
    if (d->episode != last_episode) last_round.clear();
    last_episode = d->episode;
    last_round.push_back(d->node);
    last_s = sg4::Engine::get_clock();
  }
  std::printf("ground-station: %ld deliveries, %.0f bytes of sensor data, the last at t = %.3f s\n", deliveries,
              bytes, last_s);
  std::printf("ground-station: last round (episode %d):", last_episode);
  for (int node : last_round) std::printf(" %d", node + 1);
  std::printf("\n");
  for (int i = 0; i < node_count; ++i) {
    std::printf("ground-station: node-%d: %ld uploads, mean hover %.6f s (predicted %.6f s), battery %.3f J\n", i + 1,
                uploads[i], uploads[i] ? hover_s[i] / uploads[i] : 0.0, predicted_hover_s[i], residual_j[i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Our arguments, apart from SimGrid's --cfg= and --log=; checked before anything is built.
  std::vector<std::string> engine_args{argv[0]};
  for (const std::string& a : uavsim::Simulation::default_simgrid_args()) engine_args.push_back(a);  // uavsim's
  std::vector<std::string> ours;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    (a.rfind("--cfg=", 0) == 0 || a.rfind("--log=", 0) == 0 ? engine_args : ours).push_back(a);  // the user's win
  }
  const std::string policy_name = ours.size() > 0 ? ours[0] : "double-q";
  int episodes = 8000;
  if (ours.size() > 1) {
    auto [end, error] = std::from_chars(ours[1].data(), ours[1].data() + ours[1].size(), episodes);
    if (error != std::errc() || end != ours[1].data() + ours[1].size() || episodes < 0 || ours.size() > 2) {
      std::fprintf(stderr, "usage: embed [POLICY [EPISODES >= 0]] [--cfg=... --log=...]\n");
      return 2;
    }
  }
  const uavsim::PolicyInfo* info = uavsim::PolicyRegistry::global().find(policy_name);
  if (info == nullptr) {
    std::fprintf(stderr, "embed: unknown policy '%s': valid policies are %s\n", policy_name.c_str(),
                 uavsim::PolicyRegistry::global().names().c_str());
    return 2;
  }

  std::vector<char*> engine_argv;
  for (std::string& a : engine_args) engine_argv.push_back(a.data());
  engine_argv.push_back(nullptr);
  int engine_argc = static_cast<int>(engine_args.size());
  sg4::Engine engine(&engine_argc, engine_argv.data());

  try {
    // The platform.
    auto* world = sg4::create_full_zone("world");
    auto* field = sg4::create_wifi_zone("field");
    field->set_parent(world);
    field->set_property("access_point", "uav");
    sg4::Host* uav_host = field->create_host("uav", 1e9);
    std::vector<sg4::Host*> node_hosts;
    for (std::size_t i = 0; i < std::size(kNodes); ++i) {
      node_hosts.push_back(field->create_host("node-" + std::to_string(i + 1), 1e9));
    }
    sg4::Link* air = field->create_link("air", std::vector<double>{kWifiRatesBps[0] / 8, kWifiRatesBps[1] / 8})->seal();
    air->set_host_wifi_rate(uav_host, 0);  // the access point itself
    for (std::size_t i = 0; i < std::size(kNodes); ++i) air->set_host_wifi_rate(node_hosts[i], kNodes[i].wifi_level);
    field->seal();
    auto* ground = sg4::create_star_zone("ground");
    ground->set_parent(world);
    sg4::Host* station_host = ground->create_host("ground-station", 1e9);
    ground->seal();
    sg4::Link* backhaul = world->create_link("backhaul", kBackhaulRateBps / 8)->set_latency(kBackhaulLatencyS)->seal();
    world->add_route(field->get_netpoint(), ground->get_netpoint(), uav_host->get_netpoint(),
                     station_host->get_netpoint(), {sg4::LinkInRoute(backhaul)}, true);
    world->seal();

    // The decision problem: the layout, the paper's defaults, and each node's upload time at its rate.
    uavsim::DecisionProblem::Config config;
    double predicted_hover_s[std::size(kNodes)];
    for (std::size_t i = 0; i < std::size(kNodes); ++i) {
      predicted_hover_s[i] = uavsim::upload_time_s(kDataBytes, kWifiRatesBps[kNodes[i].wifi_level], 0.0);
      config.nodes.push_back({{kNodes[i].x_m, kNodes[i].y_m}, kNodes[i].priority, predicted_hover_s[i]});
    }
    const uavsim::DecisionProblem problem(config);

    // uavsim's node actors on the stations.
    std::vector<std::unique_ptr<uavsim::SensorNode>> nodes;
    std::vector<uavsim::SensorNode*> node_pointers;
    for (std::size_t i = 0; i < std::size(kNodes); ++i) {
      nodes.push_back(std::make_unique<uavsim::SensorNode>(static_cast<int>(i), node_hosts[i], kDataBytes,
                                                           uavsim::NodeEnergyParams{}));
      nodes.back()->start();
      node_pointers.push_back(nodes.back().get());
    }

    // The policy, by name, with its options at their defaults.
    std::map<std::string, std::string> defaults;
    for (const uavsim::PolicyOption& option : info->options) defaults[option.key] = option.default_value;
    const uavsim::PolicyOptions options(uavsim::PolicyRegistry::section_of(policy_name), defaults);
    const uavsim::LearningParams learning;  // the paper's alpha and gamma
    uavsim::Rng rng = uavsim::Rng::for_stream(1, policy_name);
    std::unique_ptr<uavsim::Policy> policy = info->make(uavsim::PolicyContext{problem, learning, options, rng});
    uavsim::TrainingSchedule schedule;  // the paper's schedule (8000, 1000, 6400), scaled to `episodes`
    schedule.episodes = episodes;
    schedule.epsilon.hold_episodes = episodes / 8;
    schedule.epsilon.zero_episode = episodes * 4 / 5;

    // uavsim's UAV on the access point; after each upload it forwards the report to the ground station
    // without waiting (a detached put), so the forwarding does not delay its next flight.
    sg4::Mailbox* downlink = sg4::Mailbox::by_name("ground-station");
    uavsim::Uav uav(uav_host, problem, node_pointers);
    uav.set_upload_observer([downlink](const uavsim::Upload& upload) {
      auto* d = new Delivery{false, upload.node, upload.episode, upload.visit.uploaded_bytes,
                             upload.visit.reported_residual_j, upload.visit.hover_s};
      downlink->put_init(d, static_cast<std::uint64_t>(d->bytes))->detach();
    });
    uavsim::PolicyRecord record;
    record.policy = policy_name;
    uav.start([&](uavsim::World& world_of_uav) {
      uavsim::train_and_evaluate(problem, learning.gamma, schedule, *policy, world_of_uav, record);
      downlink->put(new Delivery{true}, 0);
    });

    // The user's own actor.
    sg4::Actor::create("ground-station", station_host,
                       [&] { ground_station(downlink, problem.node_count(), predicted_hover_s); });

    std::printf("embed: Wi-Fi field with the UAV as access point, %d nodes, policy %s, %d training episodes\n",
                problem.node_count(), policy_name.c_str(), policy->learns() ? episodes : 0);
    engine.run();
    uav.check_finished();

    const uavsim::EpisodeTotals& t = record.evaluation.totals;
    std::printf("uav: evaluation order:");
    for (int node : record.evaluation.order) std::printf(" %d", node + 1);
    std::printf("\nuav: energy %.3f kJ, distance %.1f m, duration %.3f s, revenue %.1f\n", t.energy_j / 1000.0,
                t.distance_m, t.duration_s, t.revenue);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed: %s\n", e.what());
    return 1;
  }
}
