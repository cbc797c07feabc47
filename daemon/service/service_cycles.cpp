
#include <algorithm>
#include <chrono>
#include <ctime>
#include <exception>
#include <optional>
#include <utility>
#include <vector>

#include "daemon/service/service_impl.hpp"

namespace gravitas::daemon::service {

using time::format_duration;

namespace {

// The local time's minute of the day, as schedule.window is written.
int local_minute_of_day() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  ::localtime_r(&now, &local);
  return local.tm_hour * 60 + local.tm_min;
}

}  // namespace

bool Service::Impl::device_finished(const DeviceSlot& slot) const {
  return !slot.runner || (config.cycles > 0 && slot.cycles_done >= config.cycles);
}

bool Service::Impl::all_finished() const {
  return config.cycles > 0 &&
         std::all_of(devices.begin(), devices.end(),
                     [&](const DeviceSlot& slot) { return device_finished(slot); });
}

void Service::Impl::start_cycle(DeviceSlot& slot, Clock::time_point now) {
  const dds::CycleStamp stamp{slot.config.id, slot.cycles_done + 1, now_unix_ns()};
  // Between full calibrations (schedule.interval) come quick checks (schedule.check_interval)
  // while there is a converged calibration with its reference to check against. Intervals are
  // between cycle starts, moved by the jitter.
  const bool checks = config.check_interval.count() > 0;
  const bool scheduled_check = checks && now < slot.next_calibration;
  CycleKind kind =
      (scheduled_check || slot.check_requested) && !slot.calibration_due && slot.runner->can_check()
          ? CycleKind::kCheck
          : CycleKind::kCalibration;
  // Outside the maintenance window a full calibration waits for it, unless a command asked for
  // it; meanwhile the checks go on where there is something to check.
  if (kind == CycleKind::kCalibration && config.window && !slot.calibration_commanded) {
    const int wait_min = config.window->minutes_until_open(local_minute_of_day());
    if (wait_min > 0) {
      if (checks && slot.runner->can_check() && now >= slot.next_check) {
        kind = CycleKind::kCheck;
      } else {
        const auto opens = now + std::chrono::minutes(wait_min);
        slot.next_due =
            checks && slot.runner->can_check() ? std::min(opens, slot.next_check) : opens;
        if (!slot.waiting_for_window) {
          slot.waiting_for_window = true;
          log(Priority::kInfo, slot.config.id +
                                   ": full calibration waits for the maintenance "
                                   "window " +
                                   config.window->to_string() + " (in " + std::to_string(wait_min) +
                                   " min)");
        }
        return;
      }
    }
  }
  slot.waiting_for_window = false;
  slot.calibration_commanded = false;
  slot.check_requested = false;
  if (kind == CycleKind::kCalibration) {
    slot.next_calibration =
        now + jittered_interval(config.interval, config.jitter, slot.config.id, stamp.cycle);
  }
  slot.next_check =
      now + jittered_interval(config.check_interval, config.jitter, slot.config.id, stamp.cycle);
  slot.next_due = checks ? std::min(slot.next_calibration, slot.next_check) : slot.next_calibration;
  slot.running = true;
  log(Priority::kDebug, std::string(to_string(kind)) + " cycle " + std::to_string(stamp.cycle) +
                            " of " + slot.config.id + " started");
  dds::ProgressRelay* relay = &progress;
  pool.start(
      slot.config.id, stamp.cycle, slot.runner,
      [relay, stamp](const estimator::TracePoint& point) {
        relay->publish(dds::to_msg(point, stamp));
      },
      kind);
}

DeviceSlot* Service::Impl::find_slot(const std::string& id) {
  const auto it = std::find_if(devices.begin(), devices.end(),
                               [&](const DeviceSlot& slot) { return slot.config.id == id; });
  return it == devices.end() ? nullptr : &*it;
}

namespace {

// What the sink stores of a cycle that ended, but its result or check.
CompletedCycle completed_cycle(const DeviceSlot& slot, const FinishedCycle& w,
                               std::int64_t finished_ns, const HealthRecord& health) {
  CompletedCycle completed;
  completed.device = &slot.config;
  completed.cycle = w.cycle;
  completed.started_ns = w.started_ns;
  completed.finished_ns = finished_ns;
  completed.health = &health.verdict;
  completed.pace = w.outcome.pace ? &*w.outcome.pace : nullptr;
  return completed;
}

}  // namespace

// Stores and publishes every cycle that ended; the ones abandoned earlier are only noted.
void Service::Impl::finish_cycles() {
  for (auto& done : pool.take_finished()) {
    DeviceSlot* slot = find_slot(done.device_id);
    if (slot != nullptr) {
      slot->running = false;
    }
    if (done.abandoned) {
      log(Priority::kNotice,
          "cycle " + std::to_string(done.cycle) + " of " + done.device_id +
              " ended after it was abandoned; nothing of it stored",
          {.device_id = done.device_id, .cycle = done.cycle});
    } else if (slot != nullptr) {
      finish_cycle(*slot, done);
    }
    if (slot != nullptr) {
      slot->abort_reason.clear();  // an abort that came after its cycle had completed
    }
    if (slot != nullptr) {
      apply_rebaselines_after_cycle(*slot);
    }
  }
}

// Stores and publishes a cycle that ended.
void Service::Impl::finish_cycle(DeviceSlot& slot, FinishedCycle& w) {
  auto& outcome = w.outcome;
  if (outcome.error) {
    fail_cycle(slot, w.cycle, outcome.error);
    return;
  }
  if (outcome.kind == CycleKind::kCheck && outcome.check) {
    finish_check(slot, w);
    return;
  }
  if (outcome.result && outcome.result->interrupted) {
    finish_interrupted(slot, w);
    return;
  }
  if (!outcome.result) {
    ++cycles_abandoned;
    log(Priority::kNotice,
        "cycle " + std::to_string(w.cycle) + " of " + slot.config.id +
            " abandoned (stop requested); nothing stored",
        {.device_id = slot.config.id, .cycle = w.cycle});
    return;
  }
  auto& result = *outcome.result;
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
  const std::int64_t finished_ns = now_unix_ns();
  slot.diagnostics_model.limits = config.thresholds.cycle;
  HealthRecord health;
  health.verdict =
      diagnostics::assess(slot.diagnostics_model, slot.diagnostics_data, slot.config.id, result);
  health.model = result.device;
  health.cycle = w.cycle;
  health.stamp_ns = finished_ns;
  health.results = result.joints;

  CompletedCycle completed = completed_cycle(slot, w, finished_ns, health);
  completed.result = &result;
  // Stored first: what is published with store_state "ok" is in the history. While the
  // store fails the cycle waits in the sink's queue and is published all the same.
  const bool stored = sink->store(completed);
  store_status = sink->status();

  const std::string what = slot.config.id + " cycle " + std::to_string(w.cycle);
  log_publish_error(what, publisher->publish_result(dds::to_msg(
                              result, dds::CycleStamp{slot.config.id, w.cycle, finished_ns})));
  publish_health(what, health);
  if (stored) {
    hand_over(slot, w.cycle, w.started_ns, result, health.verdict);
  } else {
    log(Priority::kNotice,
        what + ": calibration not given to the device: it is not stored yet (store " +
            std::string(store_state_name(store_status.state)) + ")",
        {.device_id = slot.config.id, .cycle = w.cycle});
  }

  log_changes(slot, health.verdict);
  slot.cycles_done = w.cycle;
  slot.last_completed = Clock::now();
  slot.stale = false;
  slot.calibration_due = false;
  const diagnostics::Level worst = health.verdict.level;
  slot.last_health = std::move(health);
  ++cycles_completed;

  const std::string line =
      slot.config.id + " cycle " + std::to_string(w.cycle) + ": " + result.status +
      ", worst joint " + std::string(diagnostics::to_string(worst)) + " (" +
      std::to_string(cycles_completed) + " cycles completed" +
      (stored ? ")"
              : "; not stored yet: store " + std::string(store_state_name(store_status.state)) +
                    ", " + std::to_string(store_status.queued) + " cycle(s) waiting)");
  log(worst >= diagnostics::Level::kError ? Priority::kWarning : Priority::kInfo, line,
      {.device_id = slot.config.id,
       .cycle = w.cycle,
       .level = std::string(diagnostics::to_string(worst))});
  notifier.status(line);
}

void Service::Impl::finish_interrupted(DeviceSlot& slot, FinishedCycle& w) {
  auto& result = *w.outcome.result;
  const std::string aborted = std::exchange(slot.abort_reason, {});
  if (result.interruption == estimator::Interruption::kStopRequested && aborted.empty()) {
    // The daemon stops (or the cycle overran): abandoned, as a stop always was.
    ++cycles_abandoned;
    log(Priority::kNotice, "cycle " + std::to_string(w.cycle) + " of " + slot.config.id +
                               " abandoned (stop requested); nothing stored");
    return;
  }
  if (!aborted.empty()) {
    result.interruption = estimator::Interruption::kStopRequested;
    result.interruption_reason = aborted;
  }
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
  const std::int64_t finished_ns = now_unix_ns();
  // An interruption is not a fault: the published health keeps the last verdict's levels and
  // says why; slot.last_health stays the verdict itself, so repeated interruptions do not nest.
  HealthRecord health = slot.last_health;
  if (health.empty()) {
    health.verdict.device_id = slot.config.id;
    health.model = result.device;
  }
  health.verdict =
      diagnostics::interrupted(std::move(health.verdict), slot.joints, result.interruption_reason);
  health.cycle = w.cycle;
  health.stamp_ns = finished_ns;

  CompletedCycle completed = completed_cycle(slot, w, finished_ns, health);
  completed.result = &result;
  const bool stored = sink->store(completed);
  store_status = sink->status();
  const std::string what = slot.config.id + " cycle " + std::to_string(w.cycle);
  publish_health(what, health);
  log_changes(slot, health.verdict);
  slot.cycles_done = w.cycle;
  slot.calibration_due = true;  // the next cycle calibrates again, on schedule
  ++cycles_interrupted;
  const std::string line = what + ": calibration interrupted (" +
                           std::string(estimator::to_string(result.interruption)) + ") at " +
                           std::to_string(result.interrupted_at_s) +
                           " s of device time, every joint braked: " + result.interruption_reason +
                           (stored ? "" : "; not stored yet");
  log(Priority::kNotice, line);
  notifier.status(line);
}

// Stores and publishes a quick check that ended. A failed one makes the device WARN on the
// failed joints and starts a full calibration at once, whose verdict then replaces it.
void Service::Impl::finish_check(DeviceSlot& slot, FinishedCycle& w) {
  auto& check = *w.outcome.check;
  check.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
  const std::int64_t finished_ns = now_unix_ns();
  HealthRecord health = check_record(slot.config, slot.last_health, check, w.cycle, finished_ns);

  CompletedCycle completed = completed_cycle(slot, w, finished_ns, health);
  completed.check = &check;
  const bool stored = sink->store(completed);
  store_status = sink->status();

  const std::string what = slot.config.id + " cycle " + std::to_string(w.cycle);
  publish_health(what, health);
  log_changes(slot, health.verdict);
  slot.cycles_done = w.cycle;
  slot.last_completed = Clock::now();
  slot.stale = false;
  std::string failed;
  for (const auto& joint : check.joints) {
    if (!joint.passed) {
      failed += (failed.empty() ? "" : ", ") + std::to_string(joint.joint) + " (" +
                std::string(estimator::to_string(joint.cause)) + ")";
    }
  }
  if (check.needs_calibration) {
    slot.calibration_due = true;
    slot.next_due = Clock::now();
  }
  slot.last_health = std::move(health);
  ++cycles_completed;

  const std::string line =
      what + ": quick check " + check.status +
      (failed.empty() ? "" : ", failed joint(s) " + failed) +
      (check.needs_calibration ? "; full calibration next" : "") + " (" +
      std::to_string(cycles_completed) + " cycles completed" +
      (stored ? ")"
              : "; not stored yet: store " + std::string(store_state_name(store_status.state)) +
                    ", " + std::to_string(store_status.queued) + " cycle(s) waiting)");
  log(check.needs_calibration ? Priority::kWarning : Priority::kInfo, line);
  notifier.status(line);
}

// A cycle that threw is that device's ERROR: logged, in its health (keeping the last
// estimates), nothing stored; it counts as the device's cycle, and the next one runs on
// schedule. The other devices go on.
void Service::Impl::fail_cycle(DeviceSlot& slot, std::uint64_t cycle,
                               const std::exception_ptr& error) {
  std::string what = "unknown error";
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  const std::string why = "cycle " + std::to_string(cycle) + " failed: " + what;
  log(Priority::kError, device_name(slot.config) + ": " + why + "; nothing of it stored",
      {.device_id = slot.config.id, .cycle = cycle, .level = "ERROR"});
  notifier.status(slot.config.id + ": " + why);
  auto health =
      device_error_record(slot.config, slot.last_health, slot.joints, cycle, why, now_unix_ns());
  publish_health(slot.config.id, health);
  log_changes(slot, health.verdict);
  slot.last_health = std::move(health);
  slot.cycles_done = cycle;
  slot.last_completed = Clock::now();
  slot.stale = false;
}

std::optional<std::size_t> Service::Impl::next_device_due(Clock::time_point now) const {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const auto& slot = devices[i];
    if (slot.running || device_finished(slot) || slot.next_due > now) {
      continue;
    }
    if (!best || slot.next_due < devices[*best].next_due) {
      best = i;
    }
  }
  return best;
}

void Service::Impl::check_stale(Clock::time_point now) {
  if (config.interval.count() == 0) {
    return;
  }
  const auto limit = config.interval * config.thresholds.stale_after_intervals;
  for (auto& slot : devices) {
    // A device that did not load stays ERROR with its reason: it runs no cycle to wait for.
    if (slot.runner && !slot.stale && !slot.last_health.empty() &&
        now - slot.last_completed > limit) {
      slot.stale = true;
      mark_record_stale(slot.last_health, "no completed cycle for " + format_duration(limit));
      publish_health(slot.config.id, slot.last_health);
      log(Priority::kWarning,
          slot.config.id + " is STALE: no completed cycle for " + format_duration(limit));
    }
  }
}

// A cycle that overran schedule.cycle_timeout is abandoned: reported, its device marked
// STALE; the other devices go on. Its outcome, if its thread ever ends, is discarded.
void Service::Impl::abandon_overdue(Clock::time_point now) {
  for (const auto& overdue : pool.abandon_overdue(now, config.cycle_timeout)) {
    ++cycles_abandoned;
    const std::string why = "cycle " + std::to_string(overdue.cycle) + " abandoned after " +
                            format_duration(overdue.ran) + " (schedule.cycle_timeout " +
                            format_duration(config.cycle_timeout) + ")";
    log(Priority::kError, overdue.device_id + ": " + why + "; nothing of it stored");
    notifier.status(overdue.device_id + ": " + why);
    DeviceSlot* slot = find_slot(overdue.device_id);
    if (slot != nullptr && !slot->last_health.empty()) {
      slot->stale = true;
      mark_record_stale(slot->last_health, why);
      publish_health(slot->config.id, slot->last_health);
    }
  }
}

}  // namespace gravitas::daemon::service
