#pragma once
// How a device's 1 kHz loop is paced (gravitasd --pace, daemon.pace, [[device]] pace; see
// service::embedded_config()).

#include <cstdint>
#include <optional>
#include <string_view>

namespace gravitas::daemon::pace {

enum class PaceMode : std::uint8_t {
  kNone,      ///< "none": as fast as the CPU allows (the simulator's device time only)
  kRealtime,  ///< "realtime": one period of wall time per sample, absolute deadlines
};

/// "none" or "realtime".
[[nodiscard]] std::string_view to_string(PaceMode mode);
/// nullopt for any other spelling.
[[nodiscard]] std::optional<PaceMode> pace_mode_from_string(std::string_view text);

struct PaceSettings {
  PaceMode mode = PaceMode::kNone;
  /// SCHED_FIFO priority of the paced thread, 1..99 (where the process may use it).
  int priority = 80;
  /// A write that wakes later than its deadline by more than this is a miss (seconds).
  double tolerance_s = 200e-6;
  /// A cycle with a larger fraction of missed deadlines is abandoned, not used. 0..1.
  double max_miss_fraction = 0.01;

  bool operator==(const PaceSettings&) const = default;
};

}  // namespace gravitas::daemon::pace
