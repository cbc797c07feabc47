#pragma once
// The C structs of gravitas/driver.h and the plant's C++ types, converted both ways. Used by the
// simulator plugin (C++ to C) and by the daemon's driver loader (C to C++, checked: a driver is
// foreign code, so what it hands over is validated like any other input).

#include <string>

#include "gravitas/driver.h"
#include "plant/device_description.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::plant::driver_abi {

static_assert(GRAVITAS_DRIVER_MAX_JOINTS == kMaxJoints, "the ABI and the plant agree on joints");

/// The description as the ABI carries it. Precondition: 1..kMaxJoints joints; names longer than
/// the ABI's field are cut.
[[nodiscard]] gravitas_device_description to_abi(const DeviceDescription& description);

/// A driver's description as the plant's type. Throws std::invalid_argument naming the field
/// when it is not one a calibration can use (joint count, unterminated name, a non-finite or
/// out-of-range value, limits outside the ADC span, a rotation that is not one).
[[nodiscard]] DeviceDescription from_abi(const gravitas_device_description& description);

/// Sample and command conversions for `joints` joints (no allocation: JointVector is fixed).
void to_abi(const SensorReading& reading, int joints, gravitas_sensor_reading& out);
void from_abi(const gravitas_sensor_reading& reading, int joints, SensorReading& out);
void to_abi(const MotorCommand& command, int joints, gravitas_motor_command& out);
void from_abi(const gravitas_motor_command& command, int joints, MotorCommand& out);

/// The NUL-terminated prefix of a fixed char field (the whole field if it has no NUL).
[[nodiscard]] std::string text_of(const char* field, std::size_t size);

}  // namespace gravitas::plant::driver_abi
