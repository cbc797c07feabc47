#pragma once
// What the service keeps of a device's health and the marks it adds at publication. The verdict
// itself is diagnostics' (diagnostics::assess, the one policy); this file adds what only the
// daemon knows: the cycle and time of the verdict, the estimates it rests on, and the state of
// the history store.

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/service/config.hpp"
#include "daemon/service/cycle_sink.hpp"
#include "diagnostics/health.hpp"
#include "estimator/calibration_result.hpp"
#include "estimator/quick_check.hpp"
#include "idl/gravitas.h"

namespace gravitas::daemon::service {

/// A device's latest health and what it rests on.
struct HealthRecord {
  diagnostics::DeviceHealth verdict;
  std::string model;          ///< the model's name (the result's `device`, or the configured one)
  std::uint64_t cycle = 0;    ///< the daemon's cycle the verdict is of (1-based; 0 before any)
  std::int64_t stamp_ns = 0;  ///< when the verdict was made, wall time in ns since the epoch
  std::vector<estimator::JointResult> results;  ///< that cycle's estimates; empty: none

  [[nodiscard]] bool empty() const { return verdict.joints.empty(); }
};

/// The verdict as published while the store fails: every joint at least ERROR, its message
/// saying the history is not being stored before the verdict's own. Unchanged while it works.
[[nodiscard]] diagnostics::DeviceHealth mark_store(diagnostics::DeviceHealth health,
                                                   const StoreStatus& store);

/// The DDS samples of `record` as published: mark_store applied and `store_state` named.
[[nodiscard]] std::vector<gravitas::msg::JointHealth> to_samples(const HealthRecord& record,
                                                                 const StoreStatus& store);

/// The record of a device that cannot be calibrated (diagnostics::device_error): ERROR with
/// `reason` on every joint of `last` (keeping its estimates), or fresh for `joints` joints
/// (0: the device as a whole), at `cycle` and `stamp_ns`.
[[nodiscard]] HealthRecord device_error_record(const DeviceConfig& device, HealthRecord last,
                                               int joints, std::uint64_t cycle,
                                               const std::string& reason, std::int64_t stamp_ns);

/// The record after a quick check of `last`'s calibration at `cycle` and `stamp_ns`: `last`'s
/// verdict where every joint passed; a failed joint at least WARN, its message naming the cause
/// and that a full calibration follows (which then decides). Estimates are `last`'s.
[[nodiscard]] HealthRecord check_record(const DeviceConfig& device, HealthRecord last,
                                        const estimator::CheckResult& check, std::uint64_t cycle,
                                        std::int64_t stamp_ns);

}  // namespace gravitas::daemon::service
