#pragma once
// Torque-to-current map of the pull-pull drive, from datasheet values only: what a controller
// running on the real device would use. Usable by the estimator (no simulator internals).

#include "plant/device_description.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::plant {

/// Currents that produce joint torque `torque_n_m` (towards increasing sensor voltage, N m, one
/// entry per joint) in steady state while both tendons keep at least the nominal pretension.
/// Each tendon tension is pretension +/- torque / (2 r_joint), raised together so that neither
/// falls below zero (a tendon cannot push); currents are clipped to the current limit.
/// Precondition: torque_n_m.size() == description.joint_count(). Writes into `command`.
void currents_for_torque(const DeviceDescription& description, const JointVector& torque_n_m,
                         MotorCommand& command);

/// The largest joint torque magnitude the drive can produce on `joint` (current-limited).
[[nodiscard]] double max_joint_torque_n_m(const DeviceDescription& description, int joint);

}  // namespace gravitas::plant
