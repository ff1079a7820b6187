#include "uavsim/model/faults.hpp"

#include <algorithm>

namespace uavsim {

const char* failure_name(ServiceFailure failure) {
  switch (failure) {
    case ServiceFailure::none: return "";
    case ServiceFailure::timeout: return "timeout";
    case ServiceFailure::node_off: return "node-off";
    case ServiceFailure::link_down: return "link-down";
    case ServiceFailure::node_dead: return "node-dead";
  }
  return "?";
}

const char* fault_key(FaultKind kind) {
  switch (kind) {
    case FaultKind::node_off: return "node_off";
    case FaultKind::link_down: return "link_down";
    case FaultKind::silent: return "silent";
  }
  return "?";
}

bool FaultPlan::covers(FaultKind kind, int node, double t_s) const {
  return std::any_of(faults_.begin(), faults_.end(), [&](const Fault& f) {
    return f.kind == kind && f.node == node && f.from_s <= t_s && t_s < f.until_s;
  });
}

UploadOutcome FaultPlan::upload(int node, double arrive_s, double service_s, double timeout_s) const {
  const double deadline_s = arrive_s + timeout_s;

  // The node starts when it is on and answering: skip past every outage that holds it back.
  double start_s = arrive_s;
  for (bool moved = true; moved;) {
    moved = false;
    for (const Fault& f : faults_) {
      if (f.node != node || f.kind == FaultKind::link_down) continue;
      if (f.from_s <= start_s && start_s < f.until_s) {
        start_s = f.until_s;
        moved = true;
      }
    }
  }
  if (!(start_s < deadline_s)) return {timeout_s, ServiceFailure::timeout};
  if (covers(FaultKind::link_down, node, start_s)) return {start_s - arrive_s, ServiceFailure::link_down};

  // The first failure strictly inside the upload ends it.
  const double end_s = start_s + service_s;
  double failed_s = end_s;
  ServiceFailure failure = ServiceFailure::none;
  if (deadline_s < failed_s) {
    failed_s = deadline_s;
    failure = ServiceFailure::timeout;
  }
  for (const Fault& f : faults_) {
    if (f.node != node || f.kind == FaultKind::silent) continue;  // silence does not stop an upload under way
    if (start_s < f.from_s && f.from_s < failed_s) {
      failed_s = f.from_s;
      failure = f.kind == FaultKind::node_off ? ServiceFailure::node_off : ServiceFailure::link_down;
    }
  }
  return {failed_s - arrive_s, failure};
}

}  // namespace uavsim
