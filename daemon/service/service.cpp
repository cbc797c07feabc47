#include "daemon/service/service.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "daemon/dds/command.hpp"
#include "daemon/dds/command_server.hpp"
#include "daemon/dds/conversions.hpp"
#include "daemon/dds/daemon_publisher.hpp"
#include "daemon/dds/participant.hpp"
#include "daemon/service/command_admission.hpp"
#include "daemon/service/cycle_pool.hpp"
#include "daemon/service/device_slot.hpp"
#include "daemon/service/health_assessment.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/notifier.hpp"
#include "daemon/service/rebaseline.hpp"
#include "daemon/time/duration.hpp"
#include "diagnostics/monitor.hpp"

namespace gravitas::daemon::service {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using time::format_duration;

// A cycle told to stop gets this long before the daemon exits without it; with the rest of the
// shutdown it keeps SIGTERM-to-exit under 1 s.
constexpr milliseconds kStopGrace{600};

bool same_device(const DeviceConfig& a, const DeviceConfig& b) {
  return a.id == b.id && a.model == b.model && a.seed == b.seed && a.method == b.method;
}

bool same_dds(const DaemonConfig& a, const DaemonConfig& b) {
  return a.domain_id == b.domain_id && a.network.localhost_only == b.network.localhost_only &&
         a.network.interfaces == b.network.interfaces && a.network.peers == b.network.peers &&
         a.network.discovery_servers == b.network.discovery_servers &&
         a.network.security == b.network.security && a.liveliness_lease == b.liveliness_lease;
}

}  // namespace

struct Service::Impl {
  DaemonConfig config;
  ServiceHooks hooks;
  Notifier notifier;
  std::unique_ptr<dds::Participant> participant;
  std::unique_ptr<dds::DaemonPublisher> publisher;
  dds::TopicSettings publisher_settings;
  std::unique_ptr<dds::CommandServer> commands;
  CommandAdmission admission;
  std::unique_ptr<CycleSink> sink;
  StoreStatus store_status;                            // the sink's, as of its last call
  StoreState published_store_state = StoreState::kOk;  // as every device's health last said
  std::vector<DeviceSlot> devices;
  dds::ProgressRelay progress;  // before the pool: its threads publish through it until joined
  std::optional<DaemonConfig> pending_config;
  std::uint64_t cycles_completed = 0;
  std::uint64_t cycles_abandoned = 0;
  CyclePool pool;  // last member: destroyed (its threads asked to stop and joined) first

  Impl(DaemonConfig c, ServiceHooks h)
      : config(std::move(c)), hooks(std::move(h)), pool(config.workers) {}

  // Derived from the configuration and the devices (their joints): the writers' deadline and
  // resource limits.
  [[nodiscard]] dds::TopicSettings topic_settings() const {
    dds::TopicSettings settings;
    settings.liveliness_lease = config.liveliness_lease;
    settings.diagnostics_period = config.diagnostics_period;
    if (config.interval.count() > 0) {
      settings.health_deadline = config.interval * config.thresholds.stale_after_intervals;
    }
    std::size_t joints = 0;
    for (const auto& slot : devices) {
      // A device whose model did not load publishes one record for itself (joint 0).
      joints += static_cast<std::size_t>(std::max(slot.joints, 1));
    }
    settings.fleet = dds::fleet_capacity(devices.size(), joints);
    return settings;
  }

  // A refused DDS write is the device's error, not the daemon's: logged with its cause.
  static void log_publish_error(const std::string& what, const std::string& error) {
    if (!error.empty()) {
      log(Priority::kError, what + ": DDS: " + error);
    }
  }

  // Health goes out with the history store's state (see mark_store).
  void publish_health(const std::string& what, const HealthRecord& health) {
    log_publish_error(what, publisher->publish_health(to_samples(health, store_status)));
  }

  void mark_record_stale(HealthRecord& record, const std::string& reason) const {
    record.verdict = diagnostics::mark_stale(std::move(record.verdict), reason);
    record.stamp_ns = wall_ns();
  }

  // After the store failed or recovered, every device's health says so at once, not only at its
  // next cycle.
  void follow_store() {
    sink->retry();
    store_status = sink->status();
    if (store_status.state == published_store_state) {
      return;
    }
    published_store_state = store_status.state;
    for (const auto& slot : devices) {
      if (!slot.last_health.empty()) {
        publish_health(slot.config.id, slot.last_health);
      }
    }
    notifier.status(store_status.state == StoreState::kOk
                        ? std::string("history: storing again")
                        : "history not stored (store " +
                              std::string(store_state_name(store_status.state)) + ")");
  }

  // Writers are created with the fleet's resource limits and deadline; when a reload changes
  // them, they are created again and every kept device's latest health republished on them.
  void update_publisher() {
    const auto settings = topic_settings();
    if (publisher && settings == publisher_settings) {
      return;
    }
    const bool recreated = publisher != nullptr;
    progress.set(nullptr);
    publisher.reset();
    publisher = std::make_unique<dds::DaemonPublisher>(*participant, settings);
    progress.set(publisher.get());
    publisher_settings = settings;
    if (!recreated) {
      return;
    }
    log(Priority::kInfo, "DDS: writers created again for " +
                             std::to_string(settings.fleet.devices) + " device(s) and " +
                             std::to_string(settings.fleet.joints) + " joint(s)");
    for (const auto& slot : devices) {
      if (!slot.last_health.empty()) {
        publish_health(slot.config.id, slot.last_health);
      }
    }
  }

  // Throws when the device cannot be set up (its model does not load or validate).
  DeviceSlot make_slot(const DeviceConfig& device) {
    DeviceSlot slot;
    slot.config = device;
    slot.runner = hooks.make_runner(config, device);
    slot.joints = hooks.joint_count(device);
    slot.diagnostics_model = diagnostics::make_diagnostics_model(device.model, slot.joints);
    slot.next_due = Clock::now();
    slot.last_completed = Clock::now();
    return slot;
  }

  // A device added while the daemon runs: one that cannot be set up becomes that device's ERROR
  // (logged, in its health), never the daemon's exit.
  DeviceSlot make_slot_or_error(const DeviceConfig& device) {
    try {
      return make_slot(device);
    } catch (const std::exception& e) {
      return unsupervised_slot(device, e.what(), wall_ns());
    }
  }

  [[nodiscard]] bool device_finished(const DeviceSlot& slot) const {
    return !slot.runner || (config.cycles > 0 && slot.cycles_done >= config.cycles);
  }

  [[nodiscard]] bool all_finished() const {
    return config.cycles > 0 &&
           std::all_of(devices.begin(), devices.end(),
                       [&](const DeviceSlot& slot) { return device_finished(slot); });
  }

  void start() {
    // Devices first: a bad model is refused before anything is opened or announced.
    for (const auto& device : config.devices) {
      devices.push_back(make_slot(device));
    }
    participant = std::make_unique<dds::Participant>(config.domain_id, config.network, "gravitasd");
    update_publisher();
    commands = std::make_unique<dds::CommandServer>(*participant);
    sink = hooks.make_sink(config);
    store_status = sink->status();
    for (auto& slot : devices) {
      warm_up(slot, *sink);
    }
    const std::string summary = std::to_string(devices.size()) + " device(s), DDS domain " +
                                std::to_string(config.domain_id) + ", interval " +
                                format_duration(config.interval);
    log(Priority::kInfo, "gravitasd ready: " + summary +
                             (config.network.localhost_only ? ", localhost only" : ", network") +
                             (config.network.security ? ", DDS security on" : "") +
                             (config.test_mode ? ", TEST MODE (fault injection accepted)" : ""));
    if (config.command_token.empty() && !config.network.security && !config.test_mode) {
      log(Priority::kNotice,
          "commands: no [commands] token and no [dds.security]: only get_state is answered; "
          "calibrate, self_test and rebaseline are refused until one is configured");
    }
    notifier.ready("ready: " + summary);
  }

  void start_cycle(DeviceSlot& slot, Clock::time_point now) {
    const dds::CycleStamp stamp{slot.config.id, slot.cycles_done + 1, wall_ns()};
    // The interval is between cycle starts, moved by the jitter.
    slot.next_due =
        now + jittered_interval(config.interval, config.jitter, slot.config.id, stamp.cycle);
    slot.running = true;
    log(Priority::kDebug,
        "cycle " + std::to_string(stamp.cycle) + " of " + slot.config.id + " started");
    dds::ProgressRelay* relay = &progress;
    pool.start(slot.config.id, stamp.cycle, slot.runner,
               [relay, stamp](const estimator::TracePoint& point) {
                 relay->publish(dds::to_msg(point, stamp));
               });
  }

  DeviceSlot* find_slot(const std::string& id) {
    const auto it = std::find_if(devices.begin(), devices.end(),
                                 [&](const DeviceSlot& slot) { return slot.config.id == id; });
    return it == devices.end() ? nullptr : &*it;
  }

  // Stores and publishes every cycle that ended; the ones abandoned earlier are only noted.
  void finish_cycles() {
    for (auto& done : pool.take_finished()) {
      DeviceSlot* slot = find_slot(done.device_id);
      if (slot != nullptr) {
        slot->running = false;
      }
      if (done.abandoned) {
        log(Priority::kNotice, "cycle " + std::to_string(done.cycle) + " of " + done.device_id +
                                   " ended after it was abandoned; nothing of it stored");
      } else if (slot != nullptr) {
        finish_cycle(*slot, done);
      }
      if (slot != nullptr) {
        apply_rebaselines_after_cycle(*slot);
      }
    }
  }

  // Stores and publishes a cycle that ended.
  void finish_cycle(DeviceSlot& slot, FinishedCycle& w) {
    auto& outcome = w.outcome;
    if (outcome.error) {
      fail_cycle(slot, w.cycle, outcome.error);
      return;
    }
    if (!outcome.result) {
      ++cycles_abandoned;
      log(Priority::kNotice, "cycle " + std::to_string(w.cycle) + " of " + slot.config.id +
                                 " abandoned (stop requested); nothing stored");
      return;
    }
    auto& result = *outcome.result;
    result.wall_time_s = std::chrono::duration<double>(Clock::now() - w.started).count();
    const std::int64_t finished_ns = wall_ns();
    slot.diagnostics_model.limits = cycle_limits(config.thresholds);
    HealthRecord health;
    health.verdict =
        diagnostics::assess(slot.diagnostics_model, slot.diagnostics_data, slot.config.id, result);
    health.model = result.device;
    health.cycle = w.cycle;
    health.stamp_ns = finished_ns;
    health.results = result.joints;

    CompletedCycle completed;
    completed.device = &slot.config;
    completed.cycle = w.cycle;
    completed.started_ns = w.started_ns;
    completed.finished_ns = finished_ns;
    completed.result = &result;
    completed.health = &health.verdict;
    // Stored first: what is published with store_state "ok" is in the history. While the
    // store fails the cycle waits in the sink's queue and is published all the same.
    const bool stored = sink->store(completed);
    store_status = sink->status();

    const std::string what = slot.config.id + " cycle " + std::to_string(w.cycle);
    log_publish_error(what, publisher->publish_result(dds::to_msg(
                                result, dds::CycleStamp{slot.config.id, w.cycle, finished_ns})));
    publish_health(what, health);

    log_changes(slot, health.verdict);
    slot.cycles_done = w.cycle;
    slot.last_completed = Clock::now();
    slot.stale = false;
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
    log(worst >= diagnostics::Level::kError ? Priority::kWarning : Priority::kInfo, line);
    notifier.status(line);
  }

  // A cycle that threw is that device's ERROR: logged, in its health (keeping the last
  // estimates), nothing stored; it counts as the device's cycle, and the next one runs on
  // schedule. The other devices go on.
  void fail_cycle(DeviceSlot& slot, std::uint64_t cycle, const std::exception_ptr& error) {
    std::string what = "unknown error";
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    const std::string why = "cycle " + std::to_string(cycle) + " failed: " + what;
    log(Priority::kError, device_name(slot.config) + ": " + why + "; nothing of it stored");
    notifier.status(slot.config.id + ": " + why);
    auto health =
        device_error_record(slot.config, slot.last_health, slot.joints, cycle, why, wall_ns());
    publish_health(slot.config.id, health);
    log_changes(slot, health.verdict);
    slot.last_health = std::move(health);
    slot.cycles_done = cycle;
    slot.last_completed = Clock::now();
    slot.stale = false;
  }

  std::optional<std::size_t> next_device_due(Clock::time_point now) const {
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

  dds::CommandPolicy command_policy() const {
    dds::CommandPolicy policy;
    policy.token = config.command_token;
    policy.test_mode = config.test_mode;
    policy.secure = config.network.security.has_value();
    for (const auto& slot : devices) {
      policy.device_ids.push_back(slot.config.id);
      policy.joint_counts.push_back(slot.joints);
    }
    return policy;
  }

  void handle_commands() {
    const auto policy = command_policy();
    for (const auto& request : commands->take()) {
      if (!admission.admit(request, policy.token)) {
        continue;  // over a rate limit: no reply
      }
      gravitas::msg::CommandReply reply;
      reply.client_id(request.client_id());
      reply.request_id(request.request_id());
      const auto check = dds::check_command(request, policy);
      if (!check.command) {
        reply.accepted(false);
        reply.reason(check.reason);
        admission.log_request_line(Priority::kNotice,
                                   "command '" + dds::excerpt(request.command()) + "' from '" +
                                       dds::excerpt(request.client_id()) +
                                       "' refused: " + check.reason);
        log_publish_error("reply to '" + dds::excerpt(request.client_id()) + "'",
                          commands->reply(reply));
        continue;
      }
      const auto& command = *check.command;
      reply.accepted(true);
      std::vector<DeviceSlot*> targets;
      for (auto& slot : devices) {
        if (command.device_id.empty() || slot.config.id == command.device_id) {
          targets.push_back(&slot);
        }
      }
      const bool for_one = command.kind == dds::CommandKind::kInjectFault ||
                           command.kind == dds::CommandKind::kClearFaults ||
                           command.kind == dds::CommandKind::kRebaseline;
      if (for_one && !targets.front()->runner) {
        reply.accepted(false);
        reply.reason(command.device_id + " is not supervised: " + targets.front()->load_error);
        log(Priority::kNotice, "command '" + request.command() + "' from '" + request.client_id() +
                                   "' refused: " + reply.reason());
        log_publish_error("reply to '" + request.client_id() + "'", commands->reply(reply));
        continue;
      }
      switch (command.kind) {
        case dds::CommandKind::kCalibrate:
        case dds::CommandKind::kSelfTest:
          for (auto* slot : targets) {
            slot->next_due = Clock::now();
          }
          reply.reason(std::string(dds::command_name(command.kind)) + " queued for " +
                       std::to_string(targets.size()) + " device(s); verdicts follow on " +
                       dds::topic_name(dds::Channel::kHealth));
          break;
        case dds::CommandKind::kGetState:
          for (const auto& [key, joint] : publisher->latest()) {
            if (command.device_id.empty() || key.first == command.device_id) {
              reply.state().push_back(joint);
            }
          }
          reply.reason(std::to_string(reply.state().size()) + " joint(s)");
          break;
        case dds::CommandKind::kInjectFault: {
          const std::string refused = targets.front()->runner->inject_fault(*command.fault);
          if (!refused.empty()) {
            reply.accepted(false);
            reply.reason(refused);
          } else {
            reply.reason("fault " + std::string(plant::to_string(command.fault->kind)) +
                         " on joint " + std::to_string(command.fault->joint + 1) + " of " +
                         command.device_id + " takes effect from the next cycle");
            log(Priority::kWarning, "TEST MODE: " + reply.reason());
          }
          break;
        }
        case dds::CommandKind::kClearFaults:
          targets.front()->runner->clear_faults();
          reply.reason("faults of " + command.device_id + " cleared from the next cycle");
          log(Priority::kWarning, "TEST MODE: " + reply.reason());
          break;
        case dds::CommandKind::kRebaseline:
          rebaseline(*targets.front(), *command.rebaseline, reply);
          break;
      }
      // Read-only answers are as frequent as their senders like; what changes state is always
      // logged (its sender passed the authority check and the per-client rate limit).
      const std::string line = "command '" + std::string(dds::command_name(command.kind)) +
                               "' from '" + dds::excerpt(request.client_id()) +
                               "': " + reply.reason();
      if (dds::changes_state(command.kind)) {
        log(Priority::kInfo, line);
      } else {
        admission.log_request_line(Priority::kInfo, line);
      }
      log_publish_error("reply to '" + dds::excerpt(request.client_id()) + "'",
                        commands->reply(reply));
    }
  }

  // Through the store's one writer (this thread): the mark, the closed events, the new baseline
  // and the health subscribers see.
  void rebaseline(DeviceSlot& slot, const dds::RebaselineArguments& arguments,
                  gravitas::msg::CommandReply& reply) {
    try {
      auto done = rebaseline_device(slot, *sink, arguments.joint, arguments.reason, wall_ns());
      if (!done.health.empty()) {
        publish_health(slot.config.id, done.health);
        log_changes(slot, done.health.verdict);
        slot.last_health = std::move(done.health);
      }
      reply.reason(done.summary);
      log(Priority::kNotice, done.summary);
    } catch (const std::invalid_argument& e) {
      reply.accepted(false);
      reply.reason(std::string("refused: ") + e.what());
    } catch (const std::runtime_error& e) {  // the history store fails: the device goes on
      reply.accepted(false);
      reply.reason(std::string("refused: ") + e.what());
      store_status = sink->status();
    }
  }

  void request_reload() {
    try {
      auto fresh = hooks.reload();
      validate(fresh);
      // A device whose model does not load is that device's ERROR when the config is applied.
      pending_config = std::move(fresh);
      log(Priority::kInfo, "SIGHUP: configuration re-read from " + pending_config->source +
                               (pool.none_running() ? "" : "; applied after the running cycles"));
    } catch (const std::exception& e) {
      log(Priority::kError,
          std::string("SIGHUP: configuration not reloaded, keeping the old one: ") + e.what());
    }
  }

  void apply_pending_config() {
    if (!pending_config || !pool.none_running()) {
      return;
    }
    DaemonConfig fresh = std::move(*pending_config);
    pending_config.reset();
    if (!same_dds(config, fresh)) {
      log(Priority::kWarning,
          "SIGHUP: DDS domain/network settings changed; they apply after a "
          "restart (keeping the running ones)");
      fresh.domain_id = config.domain_id;
      fresh.network = config.network;
      fresh.liveliness_lease = config.liveliness_lease;
    }
    if (fresh.storage_path != config.storage_path) {
      log(Priority::kWarning, "SIGHUP: storage path changed; it applies after a restart");
      fresh.storage_path = config.storage_path;
    }
    if (fresh.retention != config.retention) {
      log(Priority::kWarning, "SIGHUP: storage retention changed; it applies after a restart");
      fresh.retention = config.retention;
    }
    std::vector<DeviceSlot> kept;
    for (const auto& device : fresh.devices) {
      // A device that did not load is tried again: its file may have been fixed.
      auto it = std::find_if(devices.begin(), devices.end(), [&](const DeviceSlot& slot) {
        return slot.runner && same_device(slot.config, device);
      });
      if (it != devices.end()) {
        kept.push_back(std::move(*it));
        continue;
      }
      config = fresh;  // the runner factory reads the new settings
      kept.push_back(make_slot_or_error(device));
      if (kept.back().runner) {
        warm_up(kept.back(), *sink);
        log(Priority::kInfo, "SIGHUP: now supervising " + device.id + " (" + device.model + ")");
      }
    }
    config = std::move(fresh);
    devices = std::move(kept);
    update_publisher();
    for (const auto& slot : devices) {
      if (!slot.runner) {
        publish_health(slot.config.id, slot.last_health);
      }
    }
    log(Priority::kInfo, "SIGHUP: configuration applied: " + std::to_string(devices.size()) +
                             " device(s), interval " + format_duration(config.interval));
    notifier.status("reloaded: " + std::to_string(devices.size()) + " device(s)");
  }

  void check_stale(Clock::time_point now) {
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
  void abandon_overdue(Clock::time_point now) {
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

  // Stops every cycle; false if some did not stop within the grace period.
  bool stop_cycles() {
    std::vector<FinishedCycle> ended;
    const bool stopped = pool.stop_all(Clock::now() + kStopGrace, ended);
    for (const auto& done : ended) {
      // Even a cycle that completed just now is dropped: shutdown never starts a store.
      ++cycles_abandoned;
      log(Priority::kNotice, "cycle " + std::to_string(done.cycle) + " of " + done.device_id +
                                 " abandoned at stop; nothing of it stored");
    }
    return stopped;
  }

  // The daemon exits without cycles that would not stop. The estimator stops within a sample,
  // so this is the last resort for a runner that does not return (a hung device read).
  [[noreturn]] void exit_without_cycles() {
    log(Priority::kWarning, "a running cycle did not stop within " + format_duration(kStopGrace) +
                                "; exiting without it (nothing of it was stored)");
    sink.reset();
    std::_Exit(0);
  }

  int run(SignalFd& signals) {
    start();
    auto next_watchdog = Clock::now();
    auto next_liveliness = Clock::now();
    auto next_diagnostics = Clock::now() + config.diagnostics_period;
    const milliseconds liveliness_period = config.liveliness_lease / 3;
    while (true) {
      auto now = Clock::now();
      apply_pending_config();
      if (pool.none_running() && all_finished()) {
        log(Priority::kInfo,
            "completed " + std::to_string(config.cycles) + " cycle(s) per device; exiting");
        notifier.stopping("done: " + std::to_string(cycles_completed) + " cycles completed");
        if (!stop_cycles()) {
          exit_without_cycles();
        }
        return 0;
      }
      // A pending reload waits for the running cycles: none starts meanwhile.
      while (!pending_config && !pool.full()) {
        const auto due = next_device_due(now);
        if (!due) {
          break;
        }
        start_cycle(devices[*due], now);
      }
      abandon_overdue(now);
      check_stale(now);
      follow_store();
      if (now >= next_liveliness) {
        participant->assert_liveliness();
        next_liveliness = now + liveliness_period;
      }
      // ROS 2 tools expect /diagnostics about once a second (diagnostic_updater's period).
      if (config.diagnostics_period.count() > 0 && now >= next_diagnostics) {
        if (!publisher->latest().empty()) {
          log_publish_error("rt/diagnostics", publisher->publish_diagnostics(wall_ns()));
        }
        next_diagnostics = now + config.diagnostics_period;
      }
      if (notifier.watchdog_period() && now >= next_watchdog) {
        notifier.watchdog();
        next_watchdog = now + *notifier.watchdog_period();
      }

      auto wake = next_liveliness;
      if (config.diagnostics_period.count() > 0) {
        wake = std::min(wake, next_diagnostics);
      }
      if (notifier.watchdog_period()) {
        wake = std::min(wake, next_watchdog);
      }
      if (!pool.full()) {
        for (const auto& slot : devices) {
          if (!slot.running && !device_finished(slot)) {
            wake = std::min(wake, slot.next_due);
          }
        }
      }
      if (const auto timeout = pool.next_timeout(config.cycle_timeout)) {
        wake = std::min(wake, *timeout);
      }
      if (const auto retry = sink->next_retry()) {
        wake = std::min(wake, *retry);
      }
      const auto timeout_ms = std::clamp<std::int64_t>(
          std::chrono::duration_cast<milliseconds>(wake - Clock::now()).count() + 1, 0, 1000);

      pollfd fds[3] = {
          {signals.fd(), POLLIN, 0}, {commands->fd(), POLLIN, 0}, {pool.fd(), POLLIN, 0}};
      const int ready = ::poll(fds, 3, static_cast<int>(timeout_ms));
      if (ready < 0 && errno != EINTR) {
        throw std::runtime_error(std::string("poll: ") + std::strerror(errno));
      }
      if ((fds[0].revents & POLLIN) != 0) {
        for (auto event = signals.read(); event != SignalEvent::kNone; event = signals.read()) {
          if (event == SignalEvent::kStop) {
            log(Priority::kInfo, "stop requested; stopping");
            admission.log_suppressed_count();
            notifier.stopping("stopping: " + std::to_string(cycles_completed) +
                              " cycles completed");
            if (!stop_cycles()) {
              exit_without_cycles();
            }
            return 0;
          }
          request_reload();
        }
      }
      if ((fds[2].revents & POLLIN) != 0) {
        finish_cycles();
      }
      if ((fds[1].revents & POLLIN) != 0) {
        handle_commands();
      }
      // A level change goes to rt/diagnostics at once, one array for the cycles of this wake-up.
      log_publish_error("rt/diagnostics", publisher->publish_level_changes());
    }
  }
};

Service::Service(DaemonConfig config, ServiceHooks hooks)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(hooks))) {}

// A running worker's jthread asks its cycle to stop and joins it.
Service::~Service() = default;

int Service::run(SignalFd& signals) { return impl_->run(signals); }

}  // namespace gravitas::daemon::service
