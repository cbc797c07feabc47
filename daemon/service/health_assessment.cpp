#include "daemon/service/health_assessment.hpp"

#include <algorithm>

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

}  // namespace gravitas::daemon::service
