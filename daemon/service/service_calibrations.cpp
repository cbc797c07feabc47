// Calibration versions: what the service gives a device of its calibrations. An accepted
// calibration (daemon/calibration/acceptance.hpp) becomes the device's next version: recorded,
// handed to the driver, published on gravitas/active_calibration. A rollback hands an earlier
// version over again. Everything here runs on the main thread, while no cycle of the device
// runs, so the driver is never called from two threads at once.

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "daemon/calibration/acceptance.hpp"
#include "daemon/service/service_impl.hpp"

namespace gravitas::daemon::service {

namespace {

// What a sink that keeps no calibration versions answers to every call about them.
[[noreturn]] void no_versions(const std::string& device_id) {
  throw std::runtime_error("this history keeps no calibration versions (" + device_id + ")");
}

}  // namespace

std::optional<calibration::Active> CycleSink::active_calibration(
    const std::string& device_id) const {
  no_versions(device_id);
}
std::uint64_t CycleSink::last_calibration_version(const std::string& device_id) const {
  no_versions(device_id);
}
std::optional<calibration::Version> CycleSink::calibration_version(const std::string& device_id,
                                                                   std::uint64_t /*version*/,
                                                                   std::uint64_t /*before*/) const {
  no_versions(device_id);
}
void CycleSink::record_version(const calibration::Version& version,
                               const calibration::Handover& /*handover*/) {
  no_versions(version.device_id);
}
void CycleSink::record_handover(const calibration::Handover& handover) {
  no_versions(handover.device_id);
}

namespace {

std::string version_name(std::uint64_t version) { return "version " + std::to_string(version); }

// "; version <v> stays in effect" for a device that has one, else `otherwise`.
std::string still_in_effect(const DeviceSlot& slot, const std::string& otherwise = {}) {
  return slot.active ? "; " + version_name(slot.active->calibration.version) + " stays in effect"
                     : otherwise;
}

}  // namespace

void Service::Impl::publish_active(const DeviceSlot& slot) {
  if (slot.active) {
    log_publish_error(slot.config.id + " active calibration",
                      publisher->publish_active(dds::to_msg(*slot.active)));
  }
}

void Service::Impl::load_active(DeviceSlot& slot) {
  try {
    slot.active = sink->active_calibration(slot.config.id);
  } catch (const std::exception& e) {
    log(Priority::kWarning,
        slot.config.id + ": the calibration version in effect is not known (" + e.what() +
            "); it is published again once a calibration is accepted",
        {.device_id = slot.config.id});
    return;
  }
  if (slot.active) {
    log(Priority::kInfo,
        slot.config.id + ": calibration " + version_name(slot.active->calibration.version) +
            " in effect (" + std::string(calibration::to_string(slot.active->handover.activation)) +
            ", " + std::string(calibration::to_string(slot.active->handover.applied)) + ")",
        {.device_id = slot.config.id});
    give_again(slot);
    publish_active(slot);
  }
}

void Service::Impl::give_again(DeviceSlot& slot) {
  // The device may have lost what it was given while gravitasd was not running (replaced,
  // reset, its storage wiped): it gets the version in effect again before any cycle runs.
  // Not a hand-over: nothing is recorded, the store's view stays what DDS publishes.
  if (!slot.runner || !slot.active) return;
  const std::string version = version_name(slot.active->calibration.version);
  const calibration::ApplyStatus sent = slot.runner->apply_calibration(
      slot.active->calibration.values, slot.active->calibration.version);
  if (sent == calibration::ApplyStatus::kFailed) {
    log(Priority::kWarning,
        slot.config.id + ": the driver refused calibration " + version +
            " at start; the device has no calibration from gravitasd until one is accepted",
        {.device_id = slot.config.id});
  } else if (sent == calibration::ApplyStatus::kApplied) {
    log(Priority::kInfo, slot.config.id + ": calibration " + version + " given to the device again",
        {.device_id = slot.config.id});
  }
}

void Service::Impl::hand_over(DeviceSlot& slot, std::uint64_t cycle, std::int64_t started_ns,
                              const estimator::CalibrationResult& result,
                              const diagnostics::DeviceHealth& verdict) {
  const std::string what = slot.config.id + " cycle " + std::to_string(cycle);
  if (const std::string refused = calibration::refusal(result, verdict); !refused.empty()) {
    log(Priority::kNotice,
        what + ": calibration not given to the device: " + refused + still_in_effect(slot),
        {.device_id = slot.config.id, .cycle = cycle});
    return;
  }
  calibration::Version version;
  version.device_id = slot.config.id;
  version.model = result.device;
  version.cycle = cycle;
  version.calibrated_ns = started_ns;
  version.values = calibration::values_of(result);
  try {
    // The number comes from the store, so a restart never hands out one twice.
    version.version = sink->last_calibration_version(slot.config.id) + 1;
  } catch (const std::exception& e) {
    log(Priority::kWarning,
        what + ": calibration not given to the device: its version cannot be recorded (" +
            e.what() + ")",
        {.device_id = slot.config.id, .cycle = cycle});
    return;
  }
  calibration::Handover handover;
  handover.device_id = slot.config.id;
  handover.version = version.version;
  handover.activation = calibration::Activation::kCalibration;
  handover.applied = slot.runner->apply_calibration(version.values, version.version);
  handover.handed_ns = now_unix_ns();
  try {
    sink->record_version(version, handover);
  } catch (const std::exception& e) {
    log(Priority::kError,
        what + ": " + version_name(version.version) + " was handed to the device (" +
            std::string(calibration::to_string(handover.applied)) +
            ") but could not be recorded: " + e.what(),
        {.device_id = slot.config.id, .cycle = cycle});
  }
  if (handover.applied == calibration::ApplyStatus::kFailed) {
    log(Priority::kWarning,
        what + ": the driver refused calibration " + version_name(version.version) +
            still_in_effect(slot, "; the device has no calibration from gravitasd"),
        {.device_id = slot.config.id, .cycle = cycle});
    return;
  }
  slot.active = calibration::Active{std::move(version), std::move(handover)};
  log(Priority::kInfo,
      what + ": calibration " + version_name(slot.active->calibration.version) + " in effect (" +
          std::string(calibration::to_string(slot.active->handover.applied)) + ")",
      {.device_id = slot.config.id, .cycle = cycle});
  publish_active(slot);
}

void Service::Impl::rollback(DeviceSlot& slot, const dds::RollbackArguments& arguments,
                             const std::string& client, gravitas::msg::CommandReply& reply) {
  const auto refuse = [&](const std::string& why) {
    reply.accepted(false);
    reply.reason("rollback of " + slot.config.id + " refused: " + why);
  };
  if (slot.running) {
    refuse("a cycle of it runs; retry when it has ended (or abort it first)");
    return;
  }
  std::optional<calibration::Active> active;
  std::optional<calibration::Version> target;
  std::uint64_t last = 0;
  try {
    active = sink->active_calibration(slot.config.id);
    if (active) {
      last = sink->last_calibration_version(slot.config.id);
      target = arguments.version != 0
                   ? sink->calibration_version(slot.config.id, arguments.version)
                   : sink->calibration_version(slot.config.id, 0, active->calibration.version);
    }
  } catch (const std::exception& e) {
    refuse(e.what());
    return;
  }
  if (!active) {
    refuse("no calibration version is in effect yet");
    return;
  }
  const std::uint64_t current = active->calibration.version;
  if (!target) {
    refuse(arguments.version != 0
               ? "it has no " + version_name(arguments.version) + " (versions 1.." +
                     std::to_string(last) + ")"
               : version_name(current) + " is in effect and there is none before it");
    return;
  }
  if (target->version == current) {
    refuse(version_name(current) + " is in effect already");
    return;
  }
  calibration::Handover handover;
  handover.device_id = slot.config.id;
  handover.version = target->version;
  handover.activation = calibration::Activation::kRollback;
  handover.reason = arguments.reason.empty() ? "by '" + client + "'" : arguments.reason;
  handover.applied = slot.runner->apply_calibration(target->values, target->version);
  handover.handed_ns = now_unix_ns();
  try {
    sink->record_handover(handover);
  } catch (const std::exception& e) {
    log(Priority::kError,
        slot.config.id + ": rollback to " + version_name(target->version) +
            " was handed to the device but could not be recorded: " + e.what(),
        {.device_id = slot.config.id});
  }
  if (handover.applied == calibration::ApplyStatus::kFailed) {
    refuse("the driver refused " + version_name(target->version) + "; " + version_name(current) +
           " stays in effect");
    return;
  }
  slot.active = calibration::Active{std::move(*target), std::move(handover)};
  publish_active(slot);
  reply.reason(slot.config.id + ": calibration " + version_name(slot.active->calibration.version) +
               " in effect (was " + std::to_string(current) + "; " +
               std::string(calibration::to_string(slot.active->handover.applied)) + ")");
}

}  // namespace gravitas::daemon::service
