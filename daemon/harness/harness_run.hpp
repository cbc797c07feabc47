#pragma once
// Runs scenarios through the daemon's own cycle and diagnostics code, in process, and measures
// detection, delay, isolation and false alarms.

#include <string>
#include <vector>

#include "daemon/harness/scenario.hpp"
#include "diagnostics/health.hpp"
#include "estimator/calibration.hpp"

namespace gravitas::daemon::harness {

struct FaultOutcome {
  ScenarioFault fault;
  bool detected = false;
  int detected_cycle = -1;
  int delay_cycles = -1;
  std::string isolated_kind;  ///< top hypothesis at detection ("" when none)
  int isolated_joint = 0;
  diagnostics::Level level = diagnostics::Level::kOk;  ///< at detection
};

struct CycleLog {
  int cycle = 0;
  diagnostics::Level level = diagnostics::Level::kOk;
  std::string message;
  std::vector<std::string> alarms;  ///< one line per joint not OK: level, message, evidence
};

struct ScenarioOutcome {
  Scenario scenario;
  int healthy_joint_cycles = 0;
  int false_alarms = 0;
  std::vector<FaultOutcome> faults;
  std::vector<CycleLog> cycles;
  double wall_time_s = 0.0;
};

struct HarnessOptions {
  estimator::CalibrationOptions calibration;
  int jobs = 1;  ///< scenarios run in parallel
};

[[nodiscard]] ScenarioOutcome run_scenario(const Scenario& scenario, const HarnessOptions& options);
[[nodiscard]] std::vector<ScenarioOutcome> run_scenarios(const std::vector<Scenario>& scenarios,
                                                         const HarnessOptions& options);

}  // namespace gravitas::daemon::harness
