#include "daemon/calibration/acceptance.hpp"

#include <algorithm>

namespace gravitas::daemon::calibration {

std::string refusal(const estimator::CalibrationResult& result,
                    const diagnostics::DeviceHealth& verdict) {
  if (result.interrupted) {
    return "the calibration was interrupted";
  }
  if (result.status != "ok") {
    return "the calibration " +
           (result.status.empty() ? std::string("has no status") : "ended " + result.status);
  }
  const bool any_converged = std::any_of(
      result.joints.begin(), result.joints.end(),
      [](const auto& joint) { return joint.status == estimator::JointStatus::kConverged; });
  if (!any_converged) {
    return "no joint converged";
  }
  for (const auto& joint : verdict.joints) {
    const bool own_check = joint.basis == diagnostics::Basis::kSelfTest ||
                           joint.basis == diagnostics::Basis::kCycleLimit;
    if (own_check && joint.level >= diagnostics::Level::kWarn) {
      return "joint " + std::to_string(joint.joint) + " failed its checks (" +
             std::string(diagnostics::to_string(joint.level)) + ": " + joint.message + ")";
    }
  }
  return {};
}

}  // namespace gravitas::daemon::calibration
