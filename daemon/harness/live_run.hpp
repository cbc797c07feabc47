#pragma once
// Live mode: the same scenarios, injected into a running gravitasd over its DDS command interface
// and scored from what its health topic says. The daemon must run with --test-mode (it refuses
// fault injection otherwise) and with a schedule interval longer than the run, so that every cycle
// is one this harness asked for: before each scenario cycle the harness sets the faults of that
// cycle (clear_faults, then inject_fault per active fault) and sends `calibrate`, then waits for
// the health of that cycle. The plant noise comes from the daemon's device seed, not the
// scenario's.

#include <atomic>
#include <chrono>
#include <ostream>
#include <string>

#include "daemon/dds/network_settings.hpp"
#include "daemon/harness/harness_run.hpp"

namespace gravitas::daemon::harness {

struct LiveOptions {
  int domain_id = 0;
  std::string device_id;  ///< the daemon's device id; empty: the only device that publishes
  std::string token;      ///< the daemon's command token, if it has one
  dds::NetworkSettings network;
  std::chrono::milliseconds discovery_timeout{10000};  ///< for the daemon and its first health
  std::chrono::milliseconds cycle_timeout{600000};     ///< for the health of one cycle
};

/// Runs `scenario` against the daemon. Progress lines go to `log`. Throws std::runtime_error
/// naming what failed (no daemon, refused command, device of another model, cycle timed out,
/// daemon gone) and std::invalid_argument for a fault that does not fit the device. Stops early,
/// with the cycles scored so far, when `stop` becomes true.
[[nodiscard]] ScenarioOutcome run_live(const Scenario& scenario, const LiveOptions& options,
                                       std::ostream& log, const std::atomic<bool>& stop);

}  // namespace gravitas::daemon::harness
