#include "plant/fault.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "plant/fault_range.hpp"

namespace gravitas::plant {
namespace {

constexpr std::array<std::pair<FaultKind, std::string_view>, 10> kNames{{
    {FaultKind::kSensorGain, "sensor_gain"},
    {FaultKind::kSensorOffset, "sensor_offset"},
    {FaultKind::kSensorNoise, "sensor_noise"},
    {FaultKind::kSensorStuck, "sensor_stuck"},
    {FaultKind::kSensorNonlinearity, "sensor_nonlinearity"},
    {FaultKind::kTendonSlack, "tendon_slack"},
    {FaultKind::kTendonStiffness, "tendon_stiffness"},
    {FaultKind::kTendonFriction, "tendon_friction"},
    {FaultKind::kTendonBreak, "tendon_break"},
    {FaultKind::kMotorTorque, "motor_torque"},
}};

}  // namespace

double fault_fraction(const FaultSpec& fault, double t_s) {
  if (t_s < fault.onset_s) return 0.0;
  if (fault.profile == FaultProfile::kStep) return 1.0;
  return std::clamp((t_s - fault.onset_s) / fault.ramp_s, 0.0, 1.0);
}

double fault_level(const FaultSpec& fault, double t_s) {
  return fault.magnitude * fault_fraction(fault, t_s);
}

std::string_view to_string(FaultKind kind) {
  for (const auto& [k, name] : kNames) {
    if (k == kind) return name;
  }
  return "unknown";
}

std::optional<FaultKind> fault_kind_from_string(std::string_view name) {
  for (const auto& [k, n] : kNames) {
    if (n == name) return k;
  }
  return std::nullopt;
}

bool fault_takes_magnitude(FaultKind kind) {
  return kind != FaultKind::kSensorStuck && kind != FaultKind::kTendonBreak;
}

std::string magnitude_error(FaultKind kind, double magnitude) {
  if (!std::isfinite(magnitude)) {
    return "magnitude must be finite";
  }
  switch (kind) {
    case FaultKind::kTendonStiffness:
    case FaultKind::kMotorTorque:
      // Losing all of it (1) leaves the joint without stiffness or torque: the model is singular.
      if (magnitude < 0.0 || magnitude >= 1.0) {
        return "magnitude is the fraction lost and must be in [0, 1)";
      }
      break;
    case FaultKind::kSensorNoise:
      if (magnitude < 1.0) {
        return "magnitude is a multiple of the nominal noise and must be >= 1";
      }
      break;
    case FaultKind::kTendonSlack:
    case FaultKind::kTendonFriction:
      if (magnitude < 0.0) {
        return "magnitude must be >= 0";
      }
      break;
    case FaultKind::kSensorGain:
      // -1 would make the sensor's gain zero (or its sign flip below): no longer a sensor.
      if (magnitude <= -1.0) {
        return "relative change must be > -1";
      }
      break;
    case FaultKind::kSensorStuck:
    case FaultKind::kTendonBreak:  // no magnitude: whatever is given is not used
    case FaultKind::kSensorOffset:
    case FaultKind::kSensorNonlinearity:
      break;
  }
  return {};
}

}  // namespace gravitas::plant
