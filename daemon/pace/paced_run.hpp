#pragma once
// One paced use of a device, for any runner that has a plant::HardwareInterface: the device
// wrapped in PacedHardware, the loop on a real-time thread (realtime_thread.hpp), and what it
// measured; plus the abandonment rule and the figures' one-line form for the log.

#include <functional>
#include <optional>
#include <string>

#include "daemon/pace/pace_settings.hpp"
#include "daemon/pace/pace_statistics.hpp"
#include "daemon/pace/realtime_thread.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::daemon::pace {

struct PacedRun {
  PaceFigures figures;
  RealtimeGrant grant;
};

/// Runs `body` with `device` paced by `settings` (its priority and tolerance) on a thread of
/// its own, and waits for it. Rethrows what `body` threw.
PacedRun run_paced(plant::HardwareInterface& device, const PaceSettings& settings,
                   const std::function<void(plant::HardwareInterface&)>& body);

/// "misses 3 of 61200 periods (0.005 %) and 110 braked, jitter p50 12.0 us p99 85.0 us max 1.30 ms,
/// worst read-to-write 140.0 us, SCHED_FIFO 80" (or "normal priority").
[[nodiscard]] std::string describe(const PacedRun& run);

/// Why a cycle with these figures must be abandoned (its miss fraction is above
/// settings.max_miss_fraction), or nullopt when it may be used.
[[nodiscard]] std::optional<std::string> abandon_reason(const PaceFigures& figures,
                                                        const PaceSettings& settings);

}  // namespace gravitas::daemon::pace
