#pragma once
// The plain records the history store writes and reads. Times are wall-clock seconds since the
// Unix epoch (UTC); joints are 1-based, joint 0 means "the whole device".

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/store/severity.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/cycle_kind.hpp"
#include "estimator/quick_check.hpp"

namespace gravitas::daemon::store {

using CycleId = std::int64_t;
using RunId = std::int64_t;
using FaultId = std::int64_t;
using VerdictId = std::int64_t;

/// One start of gravitasd.
struct RunInfo {
  double started_unix_s = 0.0;
  std::string software_version{};
  std::string hostname{};
  std::int64_t pid = 0;
  nlohmann::json config = nlohmann::json::object();  ///< effective configuration, for the record
};

/// What the daemon hands to the store after a calibration cycle.
struct CycleRecord {
  /// Instance identifier (serial number); empty means "use result.device", fine for one
  /// simulated device per model.
  std::string device_id{};
  double started_unix_s = 0.0;
  double ended_unix_s = 0.0;
  std::optional<RunId> run{};
  /// Procedure settings in effect (method, degree, excitation, ...), stored verbatim.
  nlohmann::json settings = nlohmann::json::object();
  /// Of a full calibration: its result. Of a quick check: the cycle's device (model), seed,
  /// method, status and times only, no joints or trace.
  estimator::CalibrationResult result{};
  /// Set for a quick check (kind "check"): its per-joint outcome.
  std::optional<estimator::CheckResult> check{};
  /// A paced cycle's figures (an object, stored verbatim); null for a cycle not paced.
  nlohmann::json pace = nullptr;
};

struct DeviceRecord {
  std::string device_id{};
  std::string model{};
  double first_seen_unix_s = 0.0;
};

/// What a stored cycle was (estimator/cycle_kind.hpp names them).
using estimator::CycleKind;

/// A stored cycle, read back in full.
struct StoredCycle {
  CycleId id = 0;
  std::string device_id{};
  double started_unix_s = 0.0;
  double ended_unix_s = 0.0;
  std::optional<RunId> run{};
  nlohmann::json settings{};
  /// True once retention deleted this cycle's trace (result.trace is then empty).
  bool trace_dropped = false;
  CycleKind kind = CycleKind::kCalibration;
  /// Of a check: what CycleRecord::result holds for one (no joints).
  estimator::CalibrationResult result{};
  /// Of a check: its per-joint outcome, the "joints" array of report::to_json(CheckResult).
  nlohmann::json check_joints = nullptr;
  /// A paced cycle's figures (CycleRecord::pace); null when it was not paced.
  nlohmann::json pace = nullptr;
};

/// A candidate explanation of a verdict.
struct FaultHypothesis {
  std::string kind{};       ///< the plant's fault kinds: "sensor_gain", "tendon_slack", ...
  double confidence = 0.0;  ///< in [0, 1]
};

/// The health of one joint (or the device, joint 0) after one cycle.
struct HealthVerdict {
  VerdictId id = 0;  ///< assigned by the store
  std::string device_id{};
  std::optional<CycleId> cycle{};
  double time_unix_s = 0.0;
  int joint = 0;
  Severity severity = Severity::kOk;
  std::vector<FaultHypothesis> hypotheses{};           ///< ranked, most likely first
  nlohmann::json evidence = nlohmann::json::object();  ///< statistics and how far past threshold
  nlohmann::json trend = nlohmann::json::object();     ///< e.g. {"cycles_to_limit": 12}
  std::string message{};
};

/// A suspected fault from the moment it is opened until it is cleared.
struct FaultEvent {
  FaultId id = 0;  ///< assigned by the store
  std::string device_id{};
  int joint = 0;
  std::string kind{};
  Severity severity = Severity::kWarn;  ///< current level (raised by escalations)
  double confidence = 0.0;              ///< in [0, 1]
  nlohmann::json evidence = nlohmann::json::object();
  double opened_unix_s = 0.0;
  std::optional<CycleId> opened_cycle{};
  std::optional<double> escalated_unix_s{};  ///< last escalation, if any
  std::optional<double> cleared_unix_s{};    ///< empty while the fault is open
  std::optional<CycleId> cleared_cycle{};
  /// Why it was cleared when an operator's re-baseline closed it ("rebaseline: " + reason);
  /// empty when the joint returned to OK by itself.
  std::string cleared_reason{};

  [[nodiscard]] bool is_open() const { return !cleared_unix_s.has_value(); }
};

/// One row of `gravitas history`: a joint result with its cycle's context.
struct HistoryRow {
  CycleId cycle = 0;
  std::string device_id{};
  std::string model{};
  double started_unix_s = 0.0;
  std::string cycle_status{};
  std::string method{};
  /// Always a calibration: a quick check stores no joint results (see StoredCycle).
  CycleKind kind = CycleKind::kCalibration;
  estimator::JointResult result{};
};

struct HistoryFilter {
  std::optional<std::string> device_id{};
  std::optional<int> joint{};
  std::optional<double> since_unix_s{};  ///< inclusive
  std::optional<double> until_unix_s{};  ///< inclusive
  std::optional<estimator::JointStatus> status{};
  /// Keep only the newest `limit` rows (still returned oldest first).
  std::optional<std::int64_t> limit{};
};

struct FaultFilter {
  std::optional<std::string> device_id{};
  std::optional<int> joint{};
  std::optional<std::string> kind{};
  bool open_only = false;
  std::optional<double> since_unix_s{};  ///< on the opening time
  std::optional<double> until_unix_s{};
};

struct VerdictFilter {
  std::optional<std::string> device_id{};
  std::optional<int> joint{};
  std::optional<CycleId> cycle{};
  std::optional<double> since_unix_s{};
  std::optional<double> until_unix_s{};
  std::optional<std::int64_t> limit{};  ///< newest N
};

}  // namespace gravitas::daemon::store
