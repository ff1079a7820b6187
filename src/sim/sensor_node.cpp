#include "uavsim/sim/sensor_node.hpp"

#include <simgrid/Exception.hpp>
#include <simgrid/s4u.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace sg4 = simgrid::s4u;

namespace uavsim {

SensorNode::SensorNode(int index, sg4::Host* host, const NodeEnergyParams& energy, const NodeDataParams& data)
    : index_(index), host_(host), energy_(energy), data_(data), battery_(energy), buffer_(data),
      wake_(sg4::Semaphore::create(0)), uplink_(sg4::Mailbox::by_name(host->get_name() + "/uplink")) {}

SensorNode::SensorNode(int index, sg4::Host* host, double data_bytes, const NodeEnergyParams& energy)
    : SensorNode(index, host, energy, NodeDataParams{data_bytes, 0.0, std::numeric_limits<double>::infinity()}) {}

void SensorNode::start() {
  sg4::Actor::create(host_->get_name(), host_, [this] { run(); });
}

void SensorNode::reset() {
  const double now_s = sg4::Engine::get_clock();
  battery_ = NodeBattery(energy_, now_s);
  buffer_ = DataBuffer(data_, now_s);
  buried_ = false;
  requested_visit_ = 0;
  answering_ = true;
  in_flight_bytes_ = 0.0;
  delivered_bytes_ = 0.0;
}

void SensorNode::settle(double now_s) {
  if (buried_ || battery_.alive(now_s)) return;
  buffer_.lose_all(battery_.death_time_s());
  buried_ = true;
}

NodeReading SensorNode::read(double now_s) {
  settle(now_s);
  NodeReading r;
  r.alive = battery_.alive(now_s);
  r.residual_j = battery_.residual_j(now_s);
  r.buffered_bytes = buffer_.buffered_bytes(now_s);
  r.lost_bytes = buffer_.lost_bytes(now_s);
  r.generated_bytes = buffer_.generated_bytes(now_s);
  r.initial_bytes = std::min(data_.initial_bytes, data_.buffer_bytes);
  r.initial_lost_bytes = std::max(0.0, data_.initial_bytes - data_.buffer_bytes);
  r.delivered_bytes = delivered_bytes_;
  r.in_flight_bytes = in_flight_bytes_;
  r.died_at_s = r.alive ? std::numeric_limits<double>::infinity() : battery_.death_time_s();
  return r;
}

void SensorNode::set_answering(bool answering) {
  answering_ = answering;
  if (answering) wake_->release();  // a request may be pending
}

bool SensorNode::powered() const { return host_->is_on(); }

void SensorNode::power_off() {
  const double now_s = sg4::Engine::get_clock();
  // SimGrid kills the actor of a host turned off, unwinding its upload without a simgrid::Exception: the
  // data it had taken from the buffer goes back here, before the kill, so that nothing is lost uncounted.
  if (in_flight_bytes_ > 0.0) buffer_.put_back(now_s, std::exchange(in_flight_bytes_, 0.0));
  battery_.set_power(now_s, 0.0);
  buffer_.set_sensing(now_s, false);  // powered off: no drain, and no sensing either
  host_->turn_off();
}

void SensorNode::power_on() {
  host_->turn_on();
  battery_.set_power(sg4::Engine::get_clock(), energy_.idle_power_w);
  buffer_.set_sensing(sg4::Engine::get_clock(), true);
  start();  // the new actor looks for a pending request before it waits
}

void SensorNode::run() {
  sg4::Actor::self()->daemonize();
  for (;;) {
    // Extra releases (requests the node ignored, wake-ups with nothing pending) only cost a loop.
    while (requested_visit_ == 0 || !answering_) wake_->acquire();
    const UploadLinkPlan link = requested_link_;
    upload(std::exchange(requested_visit_, 0), link);
  }
}

namespace {

/// Starts the upload of `bytes` over `mailbox` with no rate bound of its own, over a route through `link`
/// whose bandwidth may rise during it. Debian's SimGrid 3.32 (CM02, TCP-gamma 0), as measured: over a route
/// with latency a flow follows its link's bandwidth up and down; over a route without latency it follows it
/// down but never above the bandwidth the link had when the flow started, however the link's bandwidth
/// rises later (a better fading block, the UAV closing in, an interferer ending; seen: a 5 MB Rayleigh
/// upload 9% longer than the block rule). The flow therefore starts while its link is at a ceiling far
/// above any rate, and the link is set back at once, no simulated time passing: the link's own bandwidth
/// is then the flow's only bound, as it is over a route with latency. This holds when the flow starts at put_async:
/// the UAV waits for the upload before the node's actor, which its request woke, runs (SimulatedWorld::visit).
/// The tests at latency 0 (RandomChannel.WithoutLatencyBothWorldsStillAgree,
/// Interference.AnUploadSpeedsUpWhenTheInterfererEnds) fail if it does not.
sg4::CommPtr put_unbounded(sg4::Mailbox* mailbox, void* payload, std::uint64_t bytes, sg4::Link* link) {
  const double bandwidth = link->get_bandwidth();
  link->set_bandwidth(kOpenLinkBytesPerS);
  const sg4::CommPtr comm = mailbox->put_async(payload, bytes);
  // A simcall lets other actors run at this instant: one that set the link meanwhile (the co-channel
  // medium) set what it should be now.
  if (link->get_bandwidth() == kOpenLinkBytesPerS) link->set_bandwidth(bandwidth);
  return comm;
}

}  // namespace

void SensorNode::send(std::uint64_t bytes, const UploadLinkPlan& link, double start_s, double death_s) {
  if (link.link != nullptr) link.link->set_bandwidth(link.draws->block_rate_bps(link.channel, link.upload, 0) / 8.0);
  const bool fading = link.link != nullptr && link.channel.fading;
  if (!fading && link.changed_by_others == nullptr) {
    if (std::isinf(death_s)) {
      uplink_->put(&report_, bytes);
    } else {
      uplink_->put(&report_, bytes, death_s - start_s);  // fails when the battery empties
    }
    return;
  }
  const sg4::CommPtr comm = put_unbounded(uplink_, &report_, bytes, fading ? link.link : link.changed_by_others);
  if (!fading) {  // the others set the bandwidth
    if (std::isinf(death_s)) {
      comm->wait();
    } else {
      comm->wait_for(death_s - start_s);  // as put's timeout: fails when the battery empties
    }
    return;
  }
  // Block fading: a new bandwidth at each block's start; SimGrid carries the flow's progress across them.
  const std::vector<sg4::CommPtr> comms{comm};
  const double block_s = link.draws->coherence_s();
  for (std::uint64_t block = 1;; ++block) {
    const double block_start_s = start_s + static_cast<double>(block) * block_s;
    if (death_s <= block_start_s) {
      comm->wait_for(death_s - sg4::Engine::get_clock());  // as put's timeout: fails when the battery empties
      return;
    }
    if (sg4::Comm::wait_any_for(comms, block_start_s - sg4::Engine::get_clock()) == 0) return;
    link.link->set_bandwidth(link.draws->block_rate_bps(link.channel, link.upload, block) / 8.0);
  }
}

void SensorNode::upload(std::uint64_t visit, const UploadLinkPlan& link) {
  const double start_s = sg4::Engine::get_clock();
  settle(start_s);
  if (!battery_.alive(start_s)) return;  // dead: it never answers, and the UAV gives up after its timeout
  const double bytes = buffer_.take(start_s);
  in_flight_bytes_ = bytes;
  report_ = {index_, visit, battery_.residual_j(start_s), bytes};
  battery_.set_power(start_s, energy_.tx_power_w);
  const double death_s = battery_.death_time_s();  // at the transmit power
  try {
    send(static_cast<std::uint64_t>(bytes), link, start_s, death_s);
    delivered_bytes_ += bytes;
  } catch (const simgrid::Exception&) {
    // The link went down, the UAV gave up, or the battery emptied during the upload: the data stays
    // buffered (and is lost with the node if it died). (When the host is turned off, SimGrid kills this
    // actor with an exception that is not a simgrid::Exception: power_off() has put the data back.)
    buffer_.put_back(sg4::Engine::get_clock(), bytes);
  }
  in_flight_bytes_ = 0.0;
  const double end_s = sg4::Engine::get_clock();
  settle(end_s);
  battery_.set_power(end_s, energy_.idle_power_w);
}

}  // namespace uavsim
