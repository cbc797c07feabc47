#include "daemon/service/health_assessment.hpp"

#include <algorithm>
#include <iterator>

#include "daemon/dds/health_msg.hpp"

namespace gravitas::daemon::service {

std::string_view store_state_name(StoreState state) {
  switch (state) {
    case StoreState::kOk:
      return "ok";
    case StoreState::kFull:
      return "full";
    case StoreState::kIoError:
      return "io_error";
    case StoreState::kBusy:
      return "busy";
    case StoreState::kFailing:
      break;
  }
  return "failing";
}

diagnostics::DeviceHealth mark_store(diagnostics::DeviceHealth health, const StoreStatus& store) {
  if (store.state == StoreState::kOk) {
    return health;
  }
  const std::string note = "history not stored (store " +
                           std::string(store_state_name(store.state)) + ", " +
                           std::to_string(store.queued) + " cycle(s) waiting): ";
  for (auto& joint : health.joints) {
    joint.level = std::max(joint.level, diagnostics::Level::kError);
    joint.message = note + joint.message;
  }
  health.level = std::max(health.level, diagnostics::Level::kError);
  return health;
}

std::vector<gravitas::msg::JointHealth> to_samples(const HealthRecord& record,
                                                   const StoreStatus& store) {
  return dds::to_msg(mark_store(record.verdict, store),
                     dds::HealthStamp{record.model, record.cycle, record.stamp_ns}, record.results,
                     store_state_name(store.state));
}

HealthRecord device_error_record(const DeviceConfig& device, HealthRecord last, int joints,
                                 std::uint64_t cycle, const std::string& reason,
                                 std::int64_t stamp_ns) {
  if (last.empty()) {
    last.verdict.device_id = device.id;
    last.model = device.model;
  }
  last.verdict = diagnostics::device_error(std::move(last.verdict), joints, reason);
  last.cycle = cycle;
  last.stamp_ns = stamp_ns;
  return last;
}

HealthRecord check_record(const DeviceConfig& device, HealthRecord last,
                          const estimator::CheckResult& check, std::uint64_t cycle,
                          std::int64_t stamp_ns) {
  if (last.empty()) {
    last.verdict.device_id = device.id;
    last.model = device.model;
  }
  for (const auto& joint : check.joints) {
    if (joint.passed) {
      continue;
    }
    auto it = std::find_if(last.verdict.joints.begin(), last.verdict.joints.end(),
                           [&](const auto& h) { return h.joint == joint.joint; });
    if (it == last.verdict.joints.end()) {
      last.verdict.joints.push_back(diagnostics::JointHealth{});
      it = std::prev(last.verdict.joints.end());
      it->joint = joint.joint;
    }
    it->level = std::max(it->level, diagnostics::Level::kWarn);
    std::string cause(estimator::to_string(joint.cause));
    if (joint.cause == estimator::CheckCause::kSelfTest) {
      cause += " (" + std::string(estimator::to_string(joint.self_test)) + ")";
    }
    it->message = "quick check failed: " + cause +
                  (joint.reason.empty() ? "" : ": " + joint.reason) +
                  "; a full calibration follows";
  }
  diagnostics::summarise(last.verdict);
  last.cycle = cycle;
  last.stamp_ns = stamp_ns;
  return last;
}

}  // namespace gravitas::daemon::service
