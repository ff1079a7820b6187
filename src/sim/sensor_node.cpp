#include "uavsim/sim/sensor_node.hpp"

#include <simgrid/s4u.hpp>

namespace sg4 = simgrid::s4u;

namespace uavsim {

SensorNode::SensorNode(int index, sg4::Host* host, double data_bytes, const NodeEnergyParams& energy)
    : index_(index), host_(host), data_bytes_(data_bytes), energy_(energy), battery_(energy), buffered_bytes_(data_bytes),
      poll_(sg4::Semaphore::create(0)), uplink_(sg4::Mailbox::by_name(host->get_name() + "/uplink")) {}

void SensorNode::start() {
  sg4::Actor::create(host_->get_name(), host_, [this] { run(); });
}

void SensorNode::reset() {
  battery_ = NodeBattery(energy_, sg4::Engine::get_clock());
  buffered_bytes_ = data_bytes_;
}

void SensorNode::run() {
  sg4::Actor::self()->daemonize();
  for (;;) {
    poll_->acquire();
    const double start_s = sg4::Engine::get_clock();
    report_ = {index_, battery_.residual_j(start_s), buffered_bytes_};
    battery_.set_power(start_s, energy_.tx_power_w);
    uplink_->put(&report_, static_cast<std::uint64_t>(buffered_bytes_));
    buffered_bytes_ = 0.0;
    battery_.set_power(sg4::Engine::get_clock(), energy_.idle_power_w);
  }
}

}  // namespace uavsim
