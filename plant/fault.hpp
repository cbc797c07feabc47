#pragma once
// Fault hooks of the simulated plant: physical degradations, settable while the device runs.

#include <cstdint>
#include <optional>
#include <string_view>

namespace gravitas::plant {

enum class FaultKind : std::uint8_t {
  kSensorGain,          ///< magnitude: relative change of the sensor gain (0.01 = +1 %)
  kSensorOffset,        ///< magnitude: offset shift in degrees
  kSensorNoise,         ///< magnitude: multiple of the nominal noise (2 = twice the noise)
  kSensorStuck,         ///< no magnitude: the channel freezes at its value at onset
  kSensorNonlinearity,  ///< magnitude: cubic error at full scale, as a fraction of full scale
  kTendonSlack,         ///< magnitude: degrees of backlash (pretension lost, cable slips)
  kTendonStiffness,     ///< magnitude: fraction of tendon stiffness lost (0.5 = -50 %)
  kTendonFriction,      ///< magnitude: relative increase of tendon/pulley friction (0.3 = +30 %)
  kTendonBreak,         ///< no magnitude: tendon A (pulling towards +q) snaps
  kMotorTorque,         ///< magnitude: fraction of motor torque constant lost (0.05 = -5 %)
};

enum class FaultProfile : std::uint8_t {
  kStep,  ///< full magnitude from onset
  kRamp,  ///< grows linearly from zero at onset to the magnitude at onset + ramp_s
};

/// One fault on one joint. Times are device (simulated) time.
struct FaultSpec {
  FaultKind kind = FaultKind::kSensorGain;
  int joint = 0;  ///< 0-based
  double magnitude = 0.0;
  FaultProfile profile = FaultProfile::kStep;
  double onset_s = 0.0;
  double ramp_s = 0.0;  ///< only for kRamp; must be > 0 then
};

/// Fraction of the fault in effect at time `t_s`: 0 before onset, 1 once fully developed.
[[nodiscard]] double fault_fraction(const FaultSpec& fault, double t_s);
/// Magnitude of `fault` in effect at time `t_s` (magnitude * fraction).
[[nodiscard]] double fault_level(const FaultSpec& fault, double t_s);
/// False for the kinds that take no magnitude (sensor_stuck, tendon_break).
[[nodiscard]] bool fault_takes_magnitude(FaultKind kind);

/// snake_case names used in scenario files and on the command topic ("sensor_gain", ...).
[[nodiscard]] std::string_view to_string(FaultKind kind);
[[nodiscard]] std::optional<FaultKind> fault_kind_from_string(std::string_view name);

}  // namespace gravitas::plant
