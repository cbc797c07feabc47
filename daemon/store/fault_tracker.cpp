#include "daemon/store/fault_tracker.hpp"

namespace gravitas::daemon::store {

FaultTracker::FaultTracker(const HistoryReader& store) {
  FaultFilter filter;
  filter.open_only = true;
  // faults() is ordered by opening time, so the newest event of a joint ends up last.
  for (auto& event : store.faults(filter)) {
    open_[{event.device_id, event.joint}].push_back(std::move(event));
  }
}

FaultChanges FaultTracker::update(HistoryWriter& store, const std::string& device_id,
                                  std::optional<CycleId> cycle, double time_unix_s,
                                  const std::vector<JointCondition>& conditions) {
  FaultChanges changes;
  for (const auto& condition : conditions) {
    if (condition.severity == Severity::kStale) {
      continue;
    }
    const std::pair<std::string, int> key{device_id, condition.joint};
    const auto it = open_.find(key);
    if (condition.severity == Severity::kOk) {
      if (it == open_.end()) {
        continue;
      }
      // Several open events of one joint only come from older writers; all end with the fault.
      for (const auto& event : it->second) {
        store.clear_fault(event.id, time_unix_s, cycle);
        ++changes.cleared;
      }
      open_.erase(it);
      continue;
    }
    if (it == open_.end()) {
      FaultEvent event;
      event.device_id = device_id;
      event.joint = condition.joint;
      event.kind = condition.kind;
      event.severity = condition.severity;
      event.confidence = condition.confidence;
      event.evidence = condition.evidence;
      event.opened_unix_s = time_unix_s;
      event.opened_cycle = cycle;
      event.id = store.open_fault(event);
      open_[key].push_back(std::move(event));
      ++changes.opened;
      continue;
    }
    FaultEvent& latest = it->second.back();
    if (latest.severity == condition.severity) {
      continue;
    }
    store.escalate_fault(latest.id, condition.severity, time_unix_s, condition.confidence,
                         condition.evidence);
    latest.severity = condition.severity;
    latest.confidence = condition.confidence;
    latest.evidence = condition.evidence;
    latest.escalated_unix_s = time_unix_s;
    ++changes.escalated;
  }
  return changes;
}

void FaultTracker::forget(const std::string& device_id, int joint) {
  std::erase_if(open_, [&](const auto& entry) {
    return entry.first.first == device_id && (joint == 0 || entry.first.second == joint);
  });
}

}  // namespace gravitas::daemon::store
