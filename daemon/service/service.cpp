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
#include <vector>

#include "daemon/service/service_impl.hpp"

namespace gravitas::daemon::service {

using std::chrono::milliseconds;
using time::format_duration;

namespace {

// A cycle told to stop gets this long before the daemon exits without it; with the rest of the
// shutdown it keeps SIGTERM-to-exit under 1 s.
constexpr milliseconds kStopGrace{600};

}  // namespace

// Derived from the configuration and the devices (their joints): the writers' deadline and
// resource limits.
dds::TopicSettings Service::Impl::topic_settings() const {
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
void Service::Impl::log_publish_error(const std::string& what, const std::string& error) {
  if (!error.empty()) {
    log(Priority::kError, what + ": DDS: " + error);
  }
}

// Health goes out with the history store's state (see mark_store).
void Service::Impl::publish_health(const std::string& what, const HealthRecord& health) {
  log_publish_error(what, publisher->publish_health(to_samples(health, store_status)));
}

void Service::Impl::mark_record_stale(HealthRecord& record, const std::string& reason) const {
  record.verdict = diagnostics::mark_stale(std::move(record.verdict), reason);
  record.stamp_ns = now_unix_ns();
}

// After the store failed or recovered, every device's health says so at once, not only at its
// next cycle.
void Service::Impl::follow_store() {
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
void Service::Impl::update_publisher() {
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
  log(Priority::kInfo, "DDS: writers created again for " + std::to_string(settings.fleet.devices) +
                           " device(s) and " + std::to_string(settings.fleet.joints) + " joint(s)");
  for (const auto& slot : devices) {
    if (!slot.last_health.empty()) {
      publish_health(slot.config.id, slot.last_health);
    }
    publish_active(slot);
  }
}

void Service::Impl::start() {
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
    load_active(slot);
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

// Stops every cycle; false if some did not stop within the grace period.
bool Service::Impl::stop_cycles() {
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
[[noreturn]] void Service::Impl::exit_without_cycles() {
  log(Priority::kWarning, "a running cycle did not stop within " + format_duration(kStopGrace) +
                              "; exiting without it (nothing of it was stored)");
  sink.reset();
  std::_Exit(0);
}

int Service::Impl::run(SignalFd& signals) {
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
        log_publish_error("rt/diagnostics", publisher->publish_diagnostics(now_unix_ns()));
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
          notifier.stopping("stopping: " + std::to_string(cycles_completed) + " cycles completed");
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

Service::Service(DaemonConfig config, ServiceHooks hooks)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(hooks))) {}

// A running worker's jthread asks its cycle to stop and joins it.
Service::~Service() = default;

int Service::run(SignalFd& signals) { return impl_->run(signals); }

}  // namespace gravitas::daemon::service
