#include "daemon/service/cycle_worker.hpp"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <stdexcept>

namespace gravitas::daemon::service {

namespace {

// Calibrations yield to the main loop and Fast DDS's threads (same process, normal priority)
// when the cores are busy, so health keeps its latency while the pool calibrates. Raising one's
// own nice value needs no privilege; where it is refused (a seccomp filter) it is left as is.
constexpr int kCycleNice = 10;

void lower_this_thread_priority() {
  const auto tid = static_cast<id_t>(::syscall(SYS_gettid));
  [[maybe_unused]] const int ignored = ::setpriority(PRIO_PROCESS, tid, kCycleNice);
}

}  // namespace

std::optional<estimator::CheckResult> CycleRunner::run_check(std::uint64_t /*cycle*/,
                                                             const std::stop_token& /*stop*/) {
  throw std::logic_error("this cycle runner has no quick check");
}

calibration::ApplyStatus CycleRunner::apply_calibration(
    const estimator::CalibrationResult& /*values*/, std::uint64_t /*version*/) {
  return calibration::ApplyStatus::kNotSupported;
}

CycleWorker::CycleWorker(std::uint64_t cycle, CycleRunner& runner, ProgressFn progress, int done_fd,
                         CycleKind kind)
    : cycle_(cycle), started_ns_(now_unix_ns()), started_(Clock::now()) {
  thread_ = std::jthread(
      [this, &runner, progress = std::move(progress), done_fd, kind](const std::stop_token& stop) {
        lower_this_thread_priority();
        CycleOutcome outcome;
        outcome.kind = kind;
        try {
          if (kind == CycleKind::kCheck) {
            outcome.check = runner.run_check(cycle_, stop);
          } else {
            outcome.result = runner.run(cycle_, stop, progress);
          }
          outcome.pace = runner.take_pace();
        } catch (...) {
          outcome.error = std::current_exception();
        }
        {
          std::lock_guard lock(mutex_);
          outcome_ = std::move(outcome);
          finished_ = true;
        }
        const std::uint64_t one = 1;
        [[maybe_unused]] const auto written = ::write(done_fd, &one, sizeof one);
      });
}

bool CycleWorker::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

CycleOutcome CycleWorker::take() {
  thread_.join();
  std::lock_guard lock(mutex_);
  return std::move(outcome_);
}

}  // namespace gravitas::daemon::service
