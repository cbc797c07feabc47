#pragma once
// An operator's re-baseline of a device or joint (after a repair or a part swap), applied on the
// main thread: the mark stored, the fault events it covers closed, the device's diagnostics
// restarted for those joints, and the health to republish. Also the warm-up's replay of stored
// results that restarts the baseline at each stored mark.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "daemon/service/cycle_sink.hpp"
#include "daemon/service/device_slot.hpp"

namespace gravitas::daemon::service {

struct RebaselineDone {
  int events_closed = 0;
  /// The slot's last health with the covered WARN/ERROR joints shown OK ("re-baselined ...");
  /// empty when the device has no health yet in this run.
  HealthRecord health;
  std::string summary;  ///< for the reply and the journal
};

/// Re-baselines `joint` (0: every joint) of the slot's device at `now_ns` (wall time): stores
/// the mark through `sink` (which closes the covered open events), resets the joints' drift
/// detectors, and, when a cycle of the device is running, has them reset again once it ends (it
/// started before the repair, so it is not part of the new baseline). Throws
/// std::invalid_argument when the device has no stored history yet.
[[nodiscard]] RebaselineDone rebaseline_device(DeviceSlot& slot, CycleSink& sink, int joint,
                                               const std::string& reason, std::int64_t now_ns);

/// After a cycle of the slot ended (stored, failed or abandoned): the re-baselines that arrived
/// while it ran restart the detectors again, so the new baseline begins with the next cycle.
void apply_rebaselines_after_cycle(DeviceSlot& slot);

/// Replays `stored` (oldest first) through the slot's diagnostics, restarting the baseline of a
/// mark's joint(s) before the first result that started at or after the mark. Returns how many
/// results count towards the current baselines (those after the device's last mark).
std::size_t replay_with_marks(DeviceSlot& slot, const std::vector<StoredResult>& stored,
                              const std::vector<RebaselinePoint>& marks,
                              diagnostics::DeviceHealth& last);

}  // namespace gravitas::daemon::service
