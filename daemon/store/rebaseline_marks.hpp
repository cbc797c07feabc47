#pragma once
// Re-baseline marks: an operator's record that a device (or one joint) was repaired or had a
// part swapped, so that its diagnostics start a new baseline. The daemon, the store's one writer,
// records a mark and closes the open fault events it covers with the operator's reason; after a
// restart the warm-up replays history only from the last mark of each joint.

#include <optional>
#include <string>
#include <vector>

#include "daemon/store/history_writer.hpp"

namespace gravitas::daemon::store {

struct RebaselineMark {
  std::string device_id;
  int joint = 0;  ///< 1-based joint, or 0 for every joint of the device
  double time_unix_s = 0.0;
  std::string reason;  ///< the operator's words (may be empty)
};

/// Schema version that added re-baseline marks (older files have none).
inline constexpr int kRebaselineVersion = 6;

/// Records `mark` and clears every fault event of that device (that joint, or all joints for 0)
/// still open, with the reason; one transaction. Returns the number of events cleared. Throws
/// std::invalid_argument for an unknown device, a negative joint or a non-finite time, and
/// StoreError on a read-only store or a database failure.
int record_rebaseline(HistoryWriter& store, const RebaselineMark& mark);

/// Every mark of `device_id`, oldest first (all devices when empty).
[[nodiscard]] std::vector<RebaselineMark> rebaseline_marks(const HistoryReader& store,
                                                           const std::string& device_id = {});

/// The reason a fault event was cleared by a re-baseline, if it was.
[[nodiscard]] std::optional<std::string> cleared_reason(const HistoryReader& store, FaultId fault);

}  // namespace gravitas::daemon::store
