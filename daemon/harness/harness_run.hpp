#pragma once
// Runs scenarios through the daemon's own cycle and diagnostics code, in process, and measures
// detection, delay, isolation and false alarms.

#include <optional>
#include <string>
#include <vector>

#include "daemon/cycle/simulated_cycle.hpp"
#include "daemon/harness/scenario.hpp"
#include "diagnostics/health.hpp"
#include "estimator/calibration.hpp"
#include "estimator/failure_cause.hpp"
#include "plant/device_model.hpp"
#include "plant/fault.hpp"

namespace gravitas::daemon::harness {

struct FaultOutcome {
  ScenarioFault fault;
  bool detected = false;
  int detected_cycle = -1;
  int delay_cycles = -1;
  std::optional<plant::FaultKind> isolated_kind;  ///< top hypothesis at detection, if any
  int isolated_joint = 0;
  double isolated_confidence = 0.0;  ///< the top hypothesis's confidence (0 when none)
  diagnostics::Level level = diagnostics::Level::kOk;  ///< at detection
  /// The faulted joint's self-test failure cause in the detecting cycle (kNone: it passed).
  estimator::FailureCause self_test_cause = estimator::FailureCause::kNone;
  /// First cycle at or above the kind's documented minimum (nullopt: never reached).
  std::optional<int> minimum_cycle;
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

/// The scenario's device model; throws std::invalid_argument for a fault on a joint it lacks.
[[nodiscard]] plant::DeviceModel load_scenario_device(const Scenario& scenario);

/// The faults in effect during cycle `c` (0-based) of `scenario`, 0-based joints; a ramp still
/// at its healthy value is left out.
[[nodiscard]] std::vector<plant::FaultSpec> faults_at(const Scenario& scenario, int c);

/// The outcomes of a scenario's faults before any cycle ran.
[[nodiscard]] std::vector<FaultOutcome> fault_outcomes(const Scenario& scenario);

/// Scores cycle `c` (0-based) of `out.scenario` from its health: false alarms before the first
/// onset (a joint turning from OK to not OK), detection at the first non-OK device verdict at or
/// after a fault's onset, isolation from the top hypothesis. `unobservable[j]` excludes joint j
/// from the healthy joint-cycles; `causes[j]` is joint j's self-test failure cause this cycle
/// (kNone where it passed or is not known); `previous` carries the joint levels from cycle to
/// cycle. Shared by the in-process and the live runs, so both are scored alike.
void record_cycle(ScenarioOutcome& out, int c, const diagnostics::DeviceHealth& health,
                  const std::vector<bool>& unobservable,
                  const std::vector<estimator::FailureCause>& causes,
                  std::vector<diagnostics::Level>& previous);

[[nodiscard]] ScenarioOutcome run_scenario(const Scenario& scenario, const HarnessOptions& options);
[[nodiscard]] std::vector<ScenarioOutcome> run_scenarios(const std::vector<Scenario>& scenarios,
                                                         const HarnessOptions& options);

}  // namespace gravitas::daemon::harness
