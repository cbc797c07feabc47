#include "daemon/service/calibrating_runner.hpp"

#include <stdexcept>
#include <utility>

#include "daemon/service/runner_support.hpp"

namespace gravitas::daemon::service {

CalibratingRunner::CalibratingRunner(std::string device_id, pace::PaceSettings pace)
    : device_id_(std::move(device_id)), pace_(std::move(pace)) {}

std::optional<pace::PacedRun> CalibratingRunner::take_pace() {
  return std::exchange(last_pace_, {});
}

LastCalibration::Entry CalibratingRunner::last_calibration() const {
  auto last = last_.get();
  if (!last) {
    throw std::logic_error("a quick check of " + device_id_ + " without a calibration");
  }
  return std::move(*last);
}

std::optional<estimator::CalibrationResult> CalibratingRunner::finish_calibration(
    std::uint64_t cycle, const std::stop_token& stop, estimator::CalibrationResult result,
    std::optional<estimator::CheckResult> reference, const std::optional<pace::PacedRun>& paced) {
  if (result.interrupted) {
    return result;  // the service records it, or drops it at shutdown
  }
  if (stop.stop_requested()) {
    return std::nullopt;
  }
  settle_pace(device_id_, cycle, paced, pace_);
  last_pace_ = paced;
  if (reference) {
    last_.set(result, std::move(*reference));
  }
  return result;
}

std::optional<estimator::CheckResult> CalibratingRunner::finish_check(
    std::uint64_t cycle, const std::stop_token& stop, estimator::CheckResult result,
    const std::optional<pace::PacedRun>& paced) {
  if (result.interrupted || stop.stop_requested()) {
    return std::nullopt;
  }
  settle_pace(device_id_, cycle, paced, pace_);
  last_pace_ = paced;
  return result;
}

}  // namespace gravitas::daemon::service
