#pragma once
// Fault signatures: how each fault kind on each joint moves every joint's estimates, in units of
// their healthy spread. Isolation compares the observed pattern of deviations with them.

#include <array>
#include <string_view>
#include <vector>

#include "diagnostics/features.hpp"
#include "plant/fault.hpp"

namespace gravitas::diagnostics {

/// Expected standardised shift of every (joint, feature) when `kind` strikes `joint`.
struct Signature {
  plant::FaultKind kind = plant::FaultKind::kSensorGain;
  int joint = 0;  ///< 1-based faulty joint
  /// The kind moves its features either way (a sensor gain or offset can rise or fall), so
  /// isolation compares directions up to sign. A one-way kind (free play, stiffness or torque
  /// lost, friction or noise gained) must match the measured direction itself: a stiffness loss
  /// lowers the backlash probe's distortion where free play raises it.
  bool two_sided = false;
  /// shift[j][f]: joint j (0-based), feature f. Only the direction matters to isolation.
  std::vector<std::array<double, kFeatureCount>> shift;
};

/// Signatures reasoned from the physics, for a device without a measured table: each fault moves
/// only its own joint's features (sensor_gain the gain, sensor_offset the offset, motor_torque the
/// torque-scaled parameters together, tendon_friction the friction, sensor_noise the residual,
/// tendon_slack the backlash and the residual, tendon_stiffness the convergence and residual).
[[nodiscard]] std::vector<Signature> generic_signatures(int joint_count);

/// Whether a fault kind can move its features in both directions (see Signature::two_sided).
[[nodiscard]] bool two_sided_kind(plant::FaultKind kind);

/// The measured table of a device model (diagnostics/measured_models.hpp), or the generic one
/// when that model was never measured.
[[nodiscard]] std::vector<Signature> signatures_for(std::string_view device, int joint_count);

}  // namespace gravitas::diagnostics
