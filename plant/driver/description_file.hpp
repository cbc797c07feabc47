#pragma once
// A driver's device described by a file beside it, for a driver that does not describe its
// device itself (describe() answers GRAVITAS_NOT_SUPPORTED). The file is either a description,
// holding only what the calibration may know a priori (CAD placements and centre-of-mass
// directions, sensor limits and ADC span, the transmission's datasheet), or a whole device model
// (plant/devices/*.toml), of which only the description is used. Keys: docs/DRIVERS.md.

#include <string>

#include "plant/device_description.hpp"

namespace gravitas::plant::driver_abi {

/// Reads and checks the description in `path` (a file of at most 1 MiB). Throws
/// std::invalid_argument naming the file and the key when it cannot be read, is not TOML, lacks
/// a key, has one it does not know, or holds a value a calibration cannot use (the same checks
/// as a driver's describe()).
[[nodiscard]] DeviceDescription load_description_file(const std::string& path);

}  // namespace gravitas::plant::driver_abi
