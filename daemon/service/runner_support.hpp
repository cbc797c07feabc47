#pragma once
// What every runner that calibrates through a plant::HardwareInterface shares: the estimator's
// progress forwarded to the progress stream while the cycle runs, and the paced loop around the
// device (daemon/pace) with its figures logged and its abandonment rule applied.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "daemon/pace/paced_run.hpp"
#include "daemon/service/cycle_runner.hpp"
#include "estimator/calibration.hpp"
#include "plant/hardware_interface.hpp"

namespace gravitas::daemon::service {

/// The estimator's progress as the progress stream's samples: one at each phase change and
/// every simulated second (no parameters: the trace is stored with the result).
class ProgressForwarder final : public estimator::CalibrationObserver {
 public:
  explicit ProgressForwarder(const ProgressFn& progress) : progress_(progress) {}
  void on_progress(const estimator::CalibrationProgress& progress) override;

 private:
  const ProgressFn& progress_;
  estimator::TracePoint point_;
};

/// How a cycle uses its device (the same type as cycle::HardwareScope): with pace = "realtime"
/// the body runs paced on a real-time thread and its figures land in `out`; else an empty scope
/// (the body runs at once on the calling thread).
using PaceScope = std::function<void(plant::HardwareInterface& device,
                                     const std::function<void(plant::HardwareInterface&)>& body)>;
[[nodiscard]] PaceScope pace_scope(const pace::PaceSettings& settings,
                                   std::optional<pace::PacedRun>& out);

/// Logs a paced cycle's figures (and, once per process, missing real-time rights); throws
/// std::runtime_error (the service then records the cycle as failed: ERROR with the reason,
/// nothing stored or diagnosed) when it missed too many deadlines. Nothing when not paced.
void settle_pace(const std::string& device_id, std::uint64_t cycle,
                 const std::optional<pace::PacedRun>& paced, const pace::PaceSettings& settings);

}  // namespace gravitas::daemon::service
