#pragma once
// The physically meaningful magnitude of each fault kind (fault.hpp), in one place: the plant
// refuses a fault outside it (SimulatedHand::inject), and so does every edge that accepts faults
// from outside (the daemon's inject_fault command) before it reaches the plant.

#include <string>

#include "plant/fault.hpp"

namespace gravitas::plant {

/// Empty when `magnitude` is one the plant accepts for `kind`: a fraction lost in [0, 1)
/// (tendon_stiffness, motor_torque), a noise multiple >= 1, a relative gain change > -1, a
/// slack or friction increase >= 0, any finite offset or nonlinearity. Else what the range is,
/// e.g. "magnitude is the fraction lost and must be in [0, 1)". Kinds without a magnitude
/// (sensor_stuck, tendon_break) ignore it: any finite value.
[[nodiscard]] std::string magnitude_error(FaultKind kind, double magnitude);

}  // namespace gravitas::plant
