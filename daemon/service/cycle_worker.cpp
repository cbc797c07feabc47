#include "daemon/service/cycle_worker.hpp"

#include <unistd.h>

namespace gravitas::daemon::service {

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

CycleWorker::CycleWorker(std::uint64_t cycle, CycleRunner& runner, ProgressFn progress, int done_fd)
    : cycle_(cycle), started_ns_(wall_ns()), started_(Clock::now()) {
  thread_ = std::jthread(
      [this, &runner, progress = std::move(progress), done_fd](const std::stop_token& stop) {
        CycleOutcome outcome;
        try {
          outcome.result = runner.run(cycle_, stop, progress);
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
