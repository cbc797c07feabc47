#pragma once
// What the main loop keeps per supervised device, and the two things done with it outside a
// cycle: the diagnostics warm-up from the store and the journal's record of level changes.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/service/config.hpp"
#include "daemon/service/cycle_runner.hpp"
#include "daemon/service/cycle_sink.hpp"
#include "daemon/service/health_assessment.hpp"
#include "diagnostics/monitor.hpp"

namespace gravitas::daemon::service {

struct DeviceSlot {
  using Clock = std::chrono::steady_clock;

  DeviceConfig config;
  std::shared_ptr<CycleRunner> runner;  ///< shared with its cycle's thread; null: load_error
  /// Why the device could not be set up (its model failed to load or validate, a device added by
  /// SIGHUP): it is ERROR with this reason and runs no cycle until a reload sets it up again.
  std::string load_error;
  bool running = false;  ///< a cycle of it runs (or, abandoned, still unwinds)
  int joints = 0;
  std::uint64_t cycles_done = 0;
  Clock::time_point next_due;          ///< the next cycle, of whichever kind
  Clock::time_point next_calibration;  ///< when checks give way to a full calibration
  /// The next cycle must be a full calibration: none since the start, a check failed, or a
  /// calibrate command.
  bool calibration_due = true;
  /// A calibrate command asked for the next calibration: it runs outside the maintenance window.
  bool calibration_commanded = false;
  bool waiting_for_window = false;  ///< logged once per wait for schedule.window
  Clock::time_point next_check;     ///< when the next quick check is due
  /// A check command: the next cycle is a quick check whatever the schedule, when one can be
  /// (no calibration due, a converged one to check against).
  bool check_requested = false;
  Clock::time_point last_completed;
  bool stale = false;
  HealthRecord last_health;  ///< the latest verdict, as published (before the store mark)
  diagnostics::DiagnosticsModel diagnostics_model;
  diagnostics::DiagnosticsData diagnostics_data;  ///< this run's history of the device
  /// Why its running cycle was asked to stop by an abort command (empty: it was not).
  std::string abort_reason;
  /// The calibration version in effect on the device, as published on
  /// gravitas/active_calibration; nullopt: none yet (or the store could not say at the start).
  std::optional<calibration::Active> active;
  /// Joints (0: all) re-baselined while a cycle of the device ran: reset again when it ends.
  std::vector<int> rebaselined_while_running;
};

/// How the journal names a device: its id and its model (file or embedded name).
[[nodiscard]] std::string device_name(const DeviceConfig& device);

/// The slot of a device that could not be set up (`error`: why): no runner, ERROR health for
/// the device as a whole (joint 0, stamped `stamp_ns`); logs the error.
[[nodiscard]] DeviceSlot unsupervised_slot(const DeviceConfig& device, const std::string& error,
                                           std::int64_t stamp_ns);

/// Replays the device's stored results through diagnostics, publishing and storing nothing, so
/// that after a restart (or a device added by SIGHUP) drift detection continues from the
/// history's baseline instead of relearning it from scratch. Logs one line when it replayed any.
void warm_up(DeviceSlot& slot, CycleSink& sink);

/// The journal shows health as it changes: one record per joint whose level moved from the
/// slot's last health.
void log_changes(const DeviceSlot& slot, const diagnostics::DeviceHealth& health);

}  // namespace gravitas::daemon::service
