#pragma once
// `gravitas health`: subscribe to the health topic and print the live health of every device
// and joint, once (the current state, which TRANSIENT_LOCAL delivers to a new reader at once) or
// following every change.

#include <atomic>
#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

#include "daemon/dds/network_settings.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

struct HealthViewOptions {
  int domain_id = 0;
  bool follow = false;
  std::string format = "table";  ///< "table" or "json"
  /// Without --follow: how long to wait for the first sample before reporting no daemon.
  std::chrono::milliseconds discovery_timeout{5000};
  NetworkSettings network;
};

/// Runs the view; returns the process exit code (0 ok, 1 no daemon answered, 2 bad options).
/// With follow, runs until `stop` becomes true.
int run_health_view(const HealthViewOptions& options, std::ostream& out, std::ostream& err,
                    const std::atomic<bool>& stop);

/// Text forms, also used by tests.
[[nodiscard]] std::string health_table(const std::vector<gravitas::msg::JointHealth>& health);
[[nodiscard]] std::string health_json(const gravitas::msg::JointHealth& joint);

}  // namespace gravitas::daemon::dds
