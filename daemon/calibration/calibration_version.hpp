#pragma once
// A calibration as its device is given it: the values of an accepted calibration with a version
// number (increasing per device), and each hand-over of a version to the device (after the cycle
// that produced it, or by a rollback). The history store keeps every version and every
// hand-over; the one in effect is the latest hand-over the device did not refuse. DDS publishes
// it on gravitas/active_calibration. Plain data; the names are the store's and the wire's.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "estimator/calibration_result.hpp"

namespace gravitas::daemon::calibration {

/// Why a version became the device's.
enum class Activation : std::uint8_t {
  kCalibration,  ///< "calibration": accepted after the cycle that produced it
  kRollback,     ///< "rollback": an operator restored it
};

/// What the device's driver did with a version it was handed.
enum class ApplyStatus : std::uint8_t {
  kApplied,       ///< "applied": the device stored it
  kNotSupported,  ///< "not_supported": the device keeps no calibration (it reads DDS, or nothing)
  kFailed,        ///< "failed": the device refused or failed; the version before stays in effect
};

[[nodiscard]] std::string_view to_string(Activation activation);
[[nodiscard]] std::optional<Activation> parse_activation(std::string_view name);
[[nodiscard]] std::string_view to_string(ApplyStatus status);
[[nodiscard]] std::optional<ApplyStatus> parse_apply_status(std::string_view name);

/// One version of a device's calibration.
struct Version {
  std::string device_id;
  std::uint64_t version = 0;  ///< 1-based, increasing per device
  std::string model;
  std::uint64_t cycle = 0;         ///< the daemon's cycle counter of the calibration
  std::int64_t calibrated_ns = 0;  ///< wall time the calibration started, ns since the epoch
  /// What the device needs of it: per joint the status, gain, offset and their 95 % intervals
  /// (values_of), and the gravity model. Nothing else of the result is filled in.
  estimator::CalibrationResult values;
};

/// One hand-over of a version to the device.
struct Handover {
  std::string device_id;
  std::uint64_t version = 0;
  std::int64_t handed_ns = 0;  ///< wall time, ns since the epoch
  Activation activation = Activation::kCalibration;
  ApplyStatus applied = ApplyStatus::kNotSupported;
  std::string reason;  ///< the operator's words for a rollback; empty otherwise
};

/// The version in effect on a device and the hand-over that made it so.
struct Active {
  Version calibration;
  Handover handover;
};

/// The part of `result` a device is given: joints with their number, status, gain, offset and
/// intervals; the gravity model; the model name.
[[nodiscard]] estimator::CalibrationResult values_of(const estimator::CalibrationResult& result);

}  // namespace gravitas::daemon::calibration
