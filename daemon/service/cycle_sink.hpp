#pragma once
// Where completed cycles go (the SQLite history). A cycle is handed over whole, once, from the
// service's main thread; the sink stores it in one transaction, or, while the store fails
// (a full disk, an I/O error), keeps it in a bounded queue and retries with backoff (see
// docs/STORE.md); status() says which, as a type the health carries. The sink also hands
// back a device's stored results and re-baseline marks, so that diagnostics continue from the
// history after a restart, and records an operator's re-baseline (the store's one writer is the
// main thread, for marks as for cycles).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/calibration/calibration_version.hpp"
#include "daemon/pace/paced_run.hpp"
#include "daemon/service/config.hpp"
#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/quick_check.hpp"

namespace gravitas::daemon::service {

struct CompletedCycle {
  const DeviceConfig* device = nullptr;
  std::uint64_t cycle = 0;      ///< 1-based per device and daemon run
  std::int64_t started_ns = 0;  ///< wall time, ns since the Unix epoch
  std::int64_t finished_ns = 0;
  /// Exactly one of `result` (a full calibration) and `check` (a quick check) is set.
  const estimator::CalibrationResult* result = nullptr;
  const estimator::CheckResult* check = nullptr;
  const diagnostics::DeviceHealth* health = nullptr;  ///< the verdict after the cycle
  const pace::PacedRun* pace = nullptr;  ///< the paced loop's figures; nullptr: not paced
};

/// A stored cycle's joint results with the cycle's start (wall time, s since the Unix epoch).
struct StoredResult {
  double started_unix_s = 0.0;
  estimator::CalibrationResult result;
};

/// An operator's re-baseline of a device or of one of its joints.
struct RebaselinePoint {
  std::string device_id;
  int joint = 0;  ///< 1-based, or 0 for every joint
  double time_unix_s = 0.0;
  std::string reason;
};

/// The history store's state, on the wire as JointHealth.store_state.
enum class StoreState : std::uint8_t {
  kOk,       ///< cycles are stored as they complete
  kFull,     ///< the disk (file system) is full: cycles wait in the queue, retried
  kIoError,  ///< an I/O error: cycles wait in the queue, retried
  kBusy,     ///< the file stayed locked by another writer: cycles wait, retried
  kFailing   ///< another store error (corrupt, permissions, ...): cycles wait, retried
};

/// "ok", "full", "io_error", "busy", "failing".
[[nodiscard]] std::string_view store_state_name(StoreState state);

struct StoreStatus {
  StoreState state = StoreState::kOk;
  std::string message;        ///< the store's error and what to do; empty when kOk
  std::size_t queued = 0;     ///< cycles waiting to be stored
  std::uint64_t dropped = 0;  ///< cycles dropped since the start because the queue was full

  friend bool operator==(const StoreStatus&, const StoreStatus&) = default;
};

class CycleSink {
 public:
  virtual ~CycleSink() = default;
  CycleSink(const CycleSink&) = delete;
  CycleSink& operator=(const CycleSink&) = delete;

  /// Stores the cycle atomically (whole or not at all): true once it is committed, false when
  /// the store fails and the cycle waits in the queue (or the queue dropped its oldest).
  /// Throws only for a malformed cycle.
  virtual bool store(const CompletedCycle& cycle) = 0;

  /// Retries the queued cycles (and a store that could not be opened) when the backoff allows;
  /// called by the main loop on every wake-up.
  virtual void retry() {}
  /// When retry() next has work; nullopt while the store works.
  [[nodiscard]] virtual std::optional<std::chrono::steady_clock::time_point> next_retry() const {
    return std::nullopt;
  }
  [[nodiscard]] virtual StoreStatus status() const { return {}; }

  /// The device's newest stored results, at most `max_cycles`, oldest first; `joint_count` is
  /// the device's joints per cycle. Only the joint results are filled in (no trace).
  [[nodiscard]] virtual std::vector<StoredResult> recent_results(const std::string& device_id,
                                                                 int joint_count,
                                                                 std::size_t max_cycles) const = 0;

  /// Every re-baseline mark of the device, oldest first.
  [[nodiscard]] virtual std::vector<RebaselinePoint> rebaseline_marks(
      const std::string& device_id) const = 0;

  /// Records the mark and closes the device's (joint's) open fault events with its reason, in
  /// one transaction; returns how many it closed. Throws std::invalid_argument when the device
  /// has no stored history yet, std::runtime_error while the store fails or cycles wait.
  virtual int rebaseline(const RebaselinePoint& mark) = 0;

  // Calibration versions (daemon/calibration): a version is handed to its device only once the
  // store can record it, so its number is never given twice. Each call throws
  // std::runtime_error while the store fails or cycles wait, std::invalid_argument for a device
  // or version it does not know; a sink that keeps no versions refuses every call.

  /// The version in effect on the device; nullopt when none was ever handed over.
  [[nodiscard]] virtual std::optional<calibration::Active> active_calibration(
      const std::string& device_id) const;
  /// The highest version number of the device, 0 when it has none.
  [[nodiscard]] virtual std::uint64_t last_calibration_version(const std::string& device_id) const;
  /// Version `version` of the device (0: the highest below `before`); nullopt when none is.
  [[nodiscard]] virtual std::optional<calibration::Version> calibration_version(
      const std::string& device_id, std::uint64_t version, std::uint64_t before = 0) const;
  /// Records a new version with its first hand-over, in one transaction.
  virtual void record_version(const calibration::Version& version,
                              const calibration::Handover& handover);
  /// Records a later hand-over of a recorded version (a rollback).
  virtual void record_handover(const calibration::Handover& handover);

 protected:
  CycleSink() = default;
};

}  // namespace gravitas::daemon::service
