#pragma once
// Turns the per-joint verdicts of successive cycles into fault events: a joint that turns WARN
// or ERROR opens an event, a change of level escalates (or lowers) it, a return to OK clears it.
// The open events are read back from the store at construction, so a restarted daemon continues
// the events it left open instead of opening duplicates.

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "daemon/store/history_writer.hpp"

namespace gravitas::daemon::store {

/// What one cycle concluded about one joint.
struct JointCondition {
  int joint = 0;  ///< 1-based
  Severity severity = Severity::kOk;
  std::string kind{};       ///< what an event opened now is called (the top hypothesis, ...)
  double confidence = 0.0;  ///< in [0, 1]
  nlohmann::json evidence = nlohmann::json::object();
};

/// How many events one update touched, for the log.
struct FaultChanges {
  int opened = 0;
  int escalated = 0;
  int cleared = 0;
};

class FaultTracker {
 public:
  /// Continues every event `store` holds open.
  explicit FaultTracker(const HistoryReader& store);

  /// Writes the events that `conditions` (one cycle of `device_id`, stored as `cycle`) open,
  /// escalate or clear. Call it inside the cycle's transaction; if that transaction is rolled
  /// back, restore a copy of the tracker taken before it. STALE counts as no evidence: it
  /// changes nothing.
  FaultChanges update(HistoryWriter& store, const std::string& device_id,
                      std::optional<CycleId> cycle, double time_unix_s,
                      const std::vector<JointCondition>& conditions);

  /// Drops the open events of `device_id`'s joint `joint` (0: every joint) that a re-baseline
  /// closed in the store (record_rebaseline), so that the next verdicts open fresh ones.
  void forget(const std::string& device_id, int joint);

  /// The events currently open, per (device id, joint), oldest first.
  [[nodiscard]] const std::map<std::pair<std::string, int>, std::vector<FaultEvent>>& open() const {
    return open_;
  }

 private:
  std::map<std::pair<std::string, int>, std::vector<FaultEvent>> open_;
};

}  // namespace gravitas::daemon::store
