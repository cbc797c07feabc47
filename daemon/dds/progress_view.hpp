#pragma once
// The progress stream as `gravitas health --follow` shows it: a line when a device's cycle
// enters another phase or joint, not one per sample.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "idl/gravitas.h"

namespace gravitas::daemon::dds {

/// "hand-1 cycle 4 calibrating joint 2 gain phase 12.5 s" ("offset phase" without a joint,
/// "calibration done" at the end); time_s is the cycle's simulated time.
[[nodiscard]] std::string progress_line(const gravitas::msg::Progress& progress);

/// Remembers each device's last (cycle, joint, phase) to tell a change from a periodic sample.
class ProgressChanges {
 public:
  /// True when `progress` starts another cycle, joint or phase of its device.
  bool changed(const gravitas::msg::Progress& progress);

 private:
  std::map<std::string, std::pair<std::uint64_t, std::pair<int, std::string>>> last_;
};

}  // namespace gravitas::daemon::dds
