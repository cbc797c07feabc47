#include "daemon/service/runner_support.hpp"

#include <mutex>
#include <stdexcept>

#include "daemon/service/log.hpp"

namespace gravitas::daemon::service {

void ProgressForwarder::on_progress(const estimator::CalibrationProgress& progress) {
  point_.time_s = progress.time_s;
  point_.joint = progress.joint;
  point_.phase.assign(progress.phase);
  progress_(point_);
}

PaceScope pace_scope(const pace::PaceSettings& settings, std::optional<pace::PacedRun>& out) {
  if (settings.mode != pace::PaceMode::kRealtime) {
    return {};
  }
  return [&settings, &out](plant::HardwareInterface& device,
                           const std::function<void(plant::HardwareInterface&)>& body) {
    out = pace::run_paced(device, settings, body);
  };
}

void settle_pace(const std::string& device_id, std::uint64_t cycle,
                 const std::optional<pace::PacedRun>& paced, const pace::PaceSettings& settings) {
  if (!paced) {
    return;
  }
  if (!paced->grant.warning.empty()) {
    static std::once_flag warned;
    std::call_once(warned, [&] {
      log(Priority::kWarning,
          "gravitasd: paced mode without full real-time rights: " + paced->grant.warning);
    });
  }
  const std::string figures = pace::describe(*paced);
  log(Priority::kInfo, device_id + " cycle " + std::to_string(cycle) + " paced: " + figures);
  if (const auto why = pace::abandon_reason(paced->figures, settings)) {
    throw std::runtime_error(*why + " (" + figures + ")");
  }
}

}  // namespace gravitas::daemon::service
