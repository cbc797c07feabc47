#include "daemon/service/device_slot.hpp"

#include <algorithm>
#include <optional>
#include <string>

#include "daemon/service/health_assessment.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/rebaseline.hpp"

namespace gravitas::daemon::service {

std::string device_name(const DeviceConfig& device) {
  return "device " + device.id + " (model " + device.model + ")";
}

DeviceSlot unsupervised_slot(const DeviceConfig& device, const std::string& error,
                             std::int64_t stamp_ns) {
  DeviceSlot slot;
  slot.config = device;
  slot.load_error = error;
  slot.next_due = DeviceSlot::Clock::now();
  slot.last_completed = DeviceSlot::Clock::now();
  const std::string why = "cannot be supervised: " + error;
  log(Priority::kError, device_name(device) + " " + why + "; it is ERROR, the other devices go on");
  slot.last_health = device_error_record(device, {}, 0, 0, why, stamp_ns);
  return slot;
}

void warm_up(DeviceSlot& slot, CycleSink& sink) {
  const auto& detector = slot.diagnostics_model.detector;
  const auto max_cycles =
      static_cast<std::size_t>(std::max(detector.baseline_cycles, detector.max_baseline_cycles));
  const auto stored = sink.recent_results(slot.config.id, slot.joints, max_cycles);
  if (stored.empty()) {
    return;
  }
  const auto marks = sink.rebaseline_marks(slot.config.id);
  diagnostics::DeviceHealth last;
  const std::size_t current = replay_with_marks(slot, stored, marks, last);
  const auto ready = std::count_if(last.joints.begin(), last.joints.end(),
                                   [](const auto& joint) { return joint.baseline_ready; });
  log(Priority::kInfo,
      slot.config.id + ": diagnostics warmed up from " + std::to_string(stored.size()) +
          " stored cycle(s)" +
          (marks.empty() ? std::string()
                         : " (" + std::to_string(current) + " after the last of " +
                               std::to_string(marks.size()) + " re-baseline mark(s))") +
          "; baseline ready on " + std::to_string(ready) + " of " +
          std::to_string(last.joints.size()) + " joint(s)");
}

void log_changes(const DeviceSlot& slot, const diagnostics::DeviceHealth& health) {
  for (const auto& joint : health.joints) {
    std::optional<diagnostics::Level> before;
    for (const auto& old : slot.last_health.verdict.joints) {
      if (old.joint == joint.joint) {
        before = old.level;
      }
    }
    if (before && *before == joint.level) {
      continue;
    }
    log(joint.level >= diagnostics::Level::kError ? Priority::kWarning : Priority::kNotice,
        slot.config.id + " joint " + std::to_string(joint.joint) + ": " +
            (before ? std::string(diagnostics::to_string(*before)) + " -> " : std::string()) +
            std::string(diagnostics::to_string(joint.level)) + ": " + joint.message,
        {.device_id = slot.config.id,
         .joint = joint.joint,
         .level = std::string(diagnostics::to_string(joint.level))});
  }
}

}  // namespace gravitas::daemon::service
