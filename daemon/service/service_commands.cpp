
#include <algorithm>
#include <chrono>
#include <exception>
#include <optional>
#include <stdexcept>
#include <vector>

#include "daemon/service/service_impl.hpp"

namespace gravitas::daemon::service {

using time::format_duration;

namespace {

bool same_device(const DeviceConfig& a, const DeviceConfig& b) {
  return a.id == b.id && a.model == b.model && a.seed == b.seed && a.method == b.method &&
         a.driver == b.driver && a.driver_config == b.driver_config &&
         a.description == b.description;
}

bool same_dds(const DaemonConfig& a, const DaemonConfig& b) {
  return a.domain_id == b.domain_id && a.network.localhost_only == b.network.localhost_only &&
         a.network.interfaces == b.network.interfaces && a.network.peers == b.network.peers &&
         a.network.discovery_servers == b.network.discovery_servers &&
         a.network.security == b.network.security && a.liveliness_lease == b.liveliness_lease;
}

}  // namespace

dds::CommandPolicy Service::Impl::command_policy() const {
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

void Service::Impl::handle_commands() {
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
      admission.log_request_line(
          Priority::kNotice, "command '" + dds::excerpt(request.command()) + "' from '" +
                                 dds::excerpt(request.client_id()) + "' refused: " + check.reason);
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
                         command.kind == dds::CommandKind::kRebaseline ||
                         command.kind == dds::CommandKind::kRollback;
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
      case dds::CommandKind::kCheck:
        for (auto* slot : targets) {
          slot->next_due = Clock::now();
          // calibrate asks for a full calibration; check for a quick check (a calibration when
          // there is nothing to check against); self_test for the cycle due.
          slot->calibration_due |= command.kind == dds::CommandKind::kCalibrate;
          slot->calibration_commanded |= command.kind == dds::CommandKind::kCalibrate;
          slot->check_requested |= command.kind == dds::CommandKind::kCheck;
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
      case dds::CommandKind::kAbort:
        abort_cycles(targets, dds::excerpt(request.client_id()), reply);
        break;
      case dds::CommandKind::kRollback:
        rollback(*targets.front(), *command.rollback, dds::excerpt(request.client_id()), reply);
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

void Service::Impl::abort_cycles(const std::vector<DeviceSlot*>& targets, const std::string& client,
                                 gravitas::msg::CommandReply& reply) {
  std::string aborted;
  for (auto* slot : targets) {
    if (slot->running && slot->abort_reason.empty() && pool.request_stop(slot->config.id)) {
      slot->abort_reason = "aborted by '" + client + "'";
      aborted += (aborted.empty() ? "" : ", ") + slot->config.id;
    }
  }
  if (aborted.empty()) {
    reply.accepted(false);
    reply.reason(targets.size() == 1
                     ? targets.front()->config.id + " runs no cycle now: nothing to abort"
                     : std::string("no device runs a cycle now: nothing to abort"));
    return;
  }
  reply.reason("aborting the running cycle of " + aborted +
               ": every joint is braked at its next sample; the cycle is recorded as interrupted");
}

// Through the store's one writer (this thread): the mark, the closed events, the new baseline
// and the health subscribers see.
void Service::Impl::rebaseline(DeviceSlot& slot, const dds::RebaselineArguments& arguments,
                               gravitas::msg::CommandReply& reply) {
  try {
    auto done = rebaseline_device(slot, *sink, arguments.joint, arguments.reason, now_unix_ns());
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

void Service::Impl::request_reload() {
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

void Service::Impl::apply_pending_config() {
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
    // A device that did not load is tried again: its file may have been fixed. One whose
    // pacing changed (its own or the daemon's) gets a new runner, which reads it.
    auto it = std::find_if(devices.begin(), devices.end(), [&](const DeviceSlot& slot) {
      return slot.runner && same_device(slot.config, device) &&
             pace_for(config, slot.config) == pace_for(fresh, device);
    });
    if (it != devices.end()) {
      kept.push_back(std::move(*it));
      continue;
    }
    config = fresh;  // the runner factory reads the new settings
    kept.push_back(make_slot_or_error(device));
    if (kept.back().runner) {
      warm_up(kept.back(), *sink);
      load_active(kept.back());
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

// Throws when the device cannot be set up (its model does not load or validate).
DeviceSlot Service::Impl::make_slot(const DeviceConfig& device) {
  DeviceSlot slot;
  slot.config = device;
  slot.runner = hooks.make_runner(config, device);
  slot.joints =
      slot.runner->joint_count() > 0 ? slot.runner->joint_count() : hooks.joint_count(device);
  slot.diagnostics_model = diagnostics::make_diagnostics_model(device.model, slot.joints);
  slot.next_due = Clock::now();
  slot.last_completed = Clock::now();
  return slot;
}

// A device added while the daemon runs: one that cannot be set up becomes that device's ERROR
// (logged, in its health), never the daemon's exit.
DeviceSlot Service::Impl::make_slot_or_error(const DeviceConfig& device) {
  try {
    return make_slot(device);
  } catch (const std::exception& e) {
    return unsupervised_slot(device, e.what(), now_unix_ns());
  }
}

}  // namespace gravitas::daemon::service
