#pragma once
// Unit-to-unit variation: no two hand-controllers off a line are the same. A device model names
// its nominal values and the manufacturing tolerances around them; `manufacture_unit` draws one
// unit's true values from a seed, so a seed is a unit, and every test of diagnostics meets a
// spread of units instead of one.
//
// Each varied parameter is nominal * (1 + u) (sensor offset: nominal + u degrees) with u uniform
// in [-tolerance, +tolerance]: a tolerance is the half-width of the band a part is accepted in,
// as datasheets state it, and a uniform draw puts units at the edges of the band as often as at
// its centre. Parameters are drawn independently, per joint, in a fixed order from SplitMix64,
// so a unit depends only on the seed and the model (not on the C++ library).
//
// Only the truth varies. The DeviceDescription (what a datasheet says) stays nominal, so an
// estimator or a prior can use the datasheet and its tolerances but never the unit's values.

#include <cstdint>

#include "plant/device_model.hpp"

namespace gravitas::plant {

/// The unit that `unit_seed` selects from the population `nominal` describes. Returns `nominal`
/// unchanged when its tolerances are disabled. Precondition: validate(nominal) passed.
[[nodiscard]] DeviceModel manufacture_unit(const DeviceModel& nominal, std::uint64_t unit_seed);

}  // namespace gravitas::plant
