#include "daemon/service/rebaseline.hpp"

#include <cstddef>

#include "daemon/time/unix_time.hpp"
#include "diagnostics/monitor.hpp"

namespace gravitas::daemon::service {

namespace {

bool covers(int mark_joint, int joint) { return mark_joint == 0 || mark_joint == joint; }

std::string joints_text(int joint) {
  return joint == 0 ? std::string("every joint") : "joint " + std::to_string(joint);
}

}  // namespace

RebaselineDone rebaseline_device(DeviceSlot& slot, CycleSink& sink, int joint,
                                 const std::string& reason, std::int64_t now_ns) {
  RebaselinePoint mark;
  mark.device_id = slot.config.id;
  mark.joint = joint;
  mark.time_unix_s = time::unix_seconds(now_ns);
  mark.reason = reason;

  RebaselineDone done;
  done.events_closed = sink.rebaseline(mark);  // stored first: what is published is in the history
  diagnostics::rebaseline(slot.diagnostics_data, joint);
  if (slot.running) {
    slot.rebaselined_while_running.push_back(joint);
  }

  const std::string shown = reason.empty() ? std::string("no reason given") : reason;
  done.health = slot.last_health;
  if (!done.health.empty()) {
    for (auto& health : done.health.verdict.joints) {
      if (covers(joint, health.joint) && health.level >= diagnostics::Level::kWarn &&
          health.level <= diagnostics::Level::kError) {
        health.level = diagnostics::Level::kOk;
        health.basis = diagnostics::Basis::kNominal;
        health.message = "re-baselined (" + shown + "); a new baseline starts with the next cycle";
        health.hypotheses.clear();
        health.evidence.clear();
        health.trend.reset();
      }
    }
    diagnostics::summarise(done.health.verdict);
    done.health.stamp_ns = now_ns;
  }
  done.summary = slot.config.id + " " + joints_text(joint) + " re-baselined (" + shown +
                 "): " + std::to_string(done.events_closed) + " open fault event(s) closed; " +
                 (slot.running ? "the running cycle started before it and is not part of the "
                                 "new baseline, which starts with the next cycle"
                               : "the next cycle starts the new baseline");
  return done;
}

void apply_rebaselines_after_cycle(DeviceSlot& slot) {
  for (const int joint : slot.rebaselined_while_running) {
    diagnostics::rebaseline(slot.diagnostics_data, joint);
  }
  slot.rebaselined_while_running.clear();
}

std::size_t replay_with_marks(DeviceSlot& slot, const std::vector<StoredResult>& stored,
                              const std::vector<RebaselinePoint>& marks,
                              diagnostics::DeviceHealth& last) {
  std::size_t next_mark = 0;
  std::size_t since_last_mark = 0;
  for (const auto& cycle : stored) {
    while (next_mark < marks.size() && marks[next_mark].time_unix_s <= cycle.started_unix_s) {
      diagnostics::rebaseline(slot.diagnostics_data, marks[next_mark].joint);
      ++next_mark;
      since_last_mark = 0;
    }
    last = diagnostics::assess(slot.diagnostics_model, slot.diagnostics_data, slot.config.id,
                               cycle.result);
    ++since_last_mark;
  }
  // Marks after the newest stored cycle: the next cycle is the new baseline's first.
  for (; next_mark < marks.size(); ++next_mark) {
    diagnostics::rebaseline(slot.diagnostics_data, marks[next_mark].joint);
    since_last_mark = 0;
  }
  return marks.empty() ? stored.size() : since_last_mark;
}

}  // namespace gravitas::daemon::service
