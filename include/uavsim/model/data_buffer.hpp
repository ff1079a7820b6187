#pragma once
// A sensor node's data buffer: sensing generates data at a constant rate into a buffer of limited size;
// what does not fit is lost. Like the battery it is brought up to date lazily, and exactly:
//
//   b(t) = min(B, b(t_u) + r (t - t_u)),   lost(t) = lost(t_u) + max(0, b(t_u) + r (t - t_u) - B)
//
// An upload takes the whole bytes of the buffer; when the node dies its buffer is lost and generation stops.
// A node powered off (faults' node_off) does not sense: generation pauses until it is powered on again, as
// its battery stops draining.

#include <algorithm>
#include <cmath>
#include <limits>

namespace uavsim {

/// Data parameters of a sensor node.
struct NodeDataParams {
  double initial_bytes = 0.0;  ///< in the buffer at the start
  double generation_bps = 0.0;  ///< sensing data generated, bits per second
  double buffer_bytes = std::numeric_limits<double>::infinity();  ///< buffer size
};

/// A node's data buffer: generation at a constant rate, overflow lost, emptied by uploads.
class DataBuffer {
 public:
  /// Holding `params.initial_bytes` (as much as fits) at `now_s`.
  explicit DataBuffer(const NodeDataParams& params, double now_s = 0.0)
      : rate_bytes_per_s_(params.generation_bps / 8.0), capacity_bytes_(params.buffer_bytes),
        buffered_bytes_(std::min(params.initial_bytes, params.buffer_bytes)),
        lost_bytes_(std::max(0.0, params.initial_bytes - params.buffer_bytes)), last_update_s_(now_s) {}

  /// Bytes waiting at `now_s`.
  double buffered_bytes(double now_s) {
    update(now_s);
    return buffered_bytes_;
  }

  /// Bytes lost so far (overflow, and the buffer of a dead node).
  double lost_bytes(double now_s) {
    update(now_s);
    return lost_bytes_;
  }

  /// Bytes generated so far, in all.
  double generated_bytes(double now_s) {
    update(now_s);
    return generated_bytes_;
  }

  /// Takes the whole bytes the buffer holds at `now_s` for an upload (the network carries whole bytes;
  /// the fraction of a byte sensed so far stays); returns what it took.
  double take(double now_s) {
    update(now_s);
    const double taken = std::floor(buffered_bytes_);
    buffered_bytes_ -= taken;
    return taken;
  }

  /// Puts back `bytes` that an upload failed to deliver (as much as fits; the rest is lost).
  void put_back(double now_s, double bytes) {
    update(now_s);
    const double room = capacity_bytes_ - buffered_bytes_;
    buffered_bytes_ += std::min(room, bytes);
    lost_bytes_ += std::max(0.0, bytes - room);
  }

  /// Sensing stops at `now_s` (`sensing` false: the node was powered off) or goes on again (true: powered on);
  /// the buffer keeps what it holds. A dead node's stays stopped.
  void set_sensing(double now_s, bool sensing) {
    update(now_s);
    sensing_ = sensing;
  }

  /// The node died at `now_s`: what it held is lost and it generates no more.
  void lose_all(double now_s) {
    update(now_s);
    lost_bytes_ += buffered_bytes_;
    buffered_bytes_ = 0.0;
    rate_bytes_per_s_ = 0.0;
  }

 private:
  void update(double now_s) {
    if (now_s < last_update_s_) now_s = last_update_s_;  // clock rounding: time never runs back
    const double generated = sensing_ ? rate_bytes_per_s_ * (now_s - last_update_s_) : 0.0;
    generated_bytes_ += generated;
    const double filled = buffered_bytes_ + generated;
    buffered_bytes_ = std::min(capacity_bytes_, filled);
    lost_bytes_ += filled - buffered_bytes_;
    last_update_s_ = now_s;
  }

  double rate_bytes_per_s_;
  double capacity_bytes_;
  double buffered_bytes_;
  double lost_bytes_;
  double generated_bytes_ = 0.0;
  double last_update_s_;
  bool sensing_ = true;
};

}  // namespace uavsim
