#pragma once
// The simulator plugin's driver_config: "key=value" pairs separated by ';', e.g.
//   "model=two-link; seed=7; take_over_after_s=5"
// Keys:
//   model              embedded model name or device TOML file (required)
//   seed               the unit (manufacturing variation) and its noise; default 1
//   unit_variation     "true" (default) or "false": the nominal unit of the model
//   refuse_motion      a reason: is_motion_permitted() answers no with it (operator present)
//   take_over_after_s  device time after open at which the device is taken over: write()
//                      answers GRAVITAS_NOT_PERMITTED and motion stays refused
//   take_over_for_s    how long a take-over lasts (default: for good)
//   applied_file       apply_calibration() writes the calibration it got to this file
//   describe           "true" (default) or "false": describe() answers GRAVITAS_NOT_SUPPORTED,
//                      as a driver that leaves its description to a file beside it
// The test hooks (refuse_motion, take_over_*) let the daemon's safety paths be exercised
// through the same code path a real driver takes.

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace gravitas::plant::simulator_driver {

struct Config {
  std::string model;
  std::uint64_t seed = 1;
  bool unit_variation = true;
  std::string refuse_motion;  ///< empty: motion permitted
  double take_over_after_s = std::numeric_limits<double>::infinity();
  double take_over_for_s = std::numeric_limits<double>::infinity();
  std::string applied_file;
  bool describe = true;
};

/// Throws std::invalid_argument naming the key and what is wrong with it.
[[nodiscard]] Config parse_config(std::string_view text);

}  // namespace gravitas::plant::simulator_driver
