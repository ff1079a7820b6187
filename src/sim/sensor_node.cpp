#include "uavsim/sim/sensor_node.hpp"

#include <simgrid/Exception.hpp>
#include <simgrid/s4u.hpp>

#include <utility>

namespace sg4 = simgrid::s4u;

namespace uavsim {

SensorNode::SensorNode(int index, sg4::Host* host, double data_bytes, const NodeEnergyParams& energy)
    : index_(index), host_(host), data_bytes_(data_bytes), energy_(energy), battery_(energy), buffered_bytes_(data_bytes),
      wake_(sg4::Semaphore::create(0)), uplink_(sg4::Mailbox::by_name(host->get_name() + "/uplink")) {}

void SensorNode::start() {
  sg4::Actor::create(host_->get_name(), host_, [this] { run(); });
}

void SensorNode::reset() {
  battery_ = NodeBattery(energy_, sg4::Engine::get_clock());
  buffered_bytes_ = data_bytes_;
  requested_visit_ = 0;
  answering_ = true;
}

void SensorNode::set_answering(bool answering) {
  answering_ = answering;
  if (answering) wake_->release();  // a request may be pending
}

bool SensorNode::powered() const { return host_->is_on(); }

void SensorNode::power_off() {
  battery_.set_power(sg4::Engine::get_clock(), 0.0);
  host_->turn_off();
}

void SensorNode::power_on() {
  host_->turn_on();
  battery_.set_power(sg4::Engine::get_clock(), energy_.idle_power_w);
  start();  // the new actor looks for a pending request before it waits
}

void SensorNode::run() {
  sg4::Actor::self()->daemonize();
  for (;;) {
    // Extra releases (requests the node ignored, wake-ups with nothing pending) only cost a loop.
    while (requested_visit_ == 0 || !answering_) wake_->acquire();
    upload(std::exchange(requested_visit_, 0));
  }
}

void SensorNode::upload(std::uint64_t visit) {
  const double start_s = sg4::Engine::get_clock();
  report_ = {index_, visit, battery_.residual_j(start_s), buffered_bytes_};
  battery_.set_power(start_s, energy_.tx_power_w);
  try {
    uplink_->put(&report_, static_cast<std::uint64_t>(buffered_bytes_));
    buffered_bytes_ = 0.0;
  } catch (const simgrid::Exception&) {
    // The link went down, or the UAV gave up during the upload: the data stays buffered. (When the host is
    // turned off, SimGrid kills this actor with an exception that is not a simgrid::Exception: it unwinds.)
  }
  battery_.set_power(sg4::Engine::get_clock(), energy_.idle_power_w);
}

}  // namespace uavsim
