#include "daemon/store/retention_worker.hpp"

#include <utility>

#include "daemon/time/unix_time.hpp"

namespace gravitas::daemon::store {

RetentionWorker::RetentionWorker(const std::filesystem::path& database, RetentionPolicy policy,
                                 std::chrono::milliseconds interval, StoreOptions options,
                                 PassFn on_pass)
    : store_(HistoryWriter::open_writer(database, options)),
      policy_(std::move(policy)),
      interval_(interval),
      on_pass_(std::move(on_pass)) {
  validate(policy_);
  if (interval_.count() <= 0) {
    throw std::invalid_argument("retention: the interval must be positive");
  }
  thread_ = std::thread([this] { loop(); });
}

RetentionWorker::~RetentionWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cancel_ = true;
  wake_.notify_all();
  thread_.join();
}

void RetentionWorker::run_now() {
  {
    std::lock_guard lock(mutex_);
    run_requested_ = true;
  }
  wake_.notify_all();
}

RetentionReport RetentionWorker::wait_for_passes(std::int64_t count) {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return passes_ >= count || failure_ != nullptr; });
  if (failure_) {
    std::rethrow_exception(failure_);
  }
  return last_report_;
}

void RetentionWorker::check() const {
  std::lock_guard lock(mutex_);
  if (failure_) {
    std::rethrow_exception(failure_);
  }
}

std::optional<std::string> RetentionWorker::take_transient_failure() {
  std::lock_guard lock(mutex_);
  return std::exchange(transient_failure_, std::nullopt);
}

void RetentionWorker::loop() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, interval_, [&] { return stop_ || run_requested_; });
      if (stop_) {
        return;
      }
      run_requested_ = false;
    }
    // The thread boundary is where an exception must be caught: it is handed to the owner
    // through check() instead of terminating the daemon.
    try {
      const auto report = store_.apply_retention(policy_, time::now_unix_s(), &cancel_);
      if (on_pass_) {
        on_pass_(report);
      }
      std::lock_guard lock(mutex_);
      last_report_ = report;
      ++passes_;
    } catch (const StoreError& e) {
      std::lock_guard lock(mutex_);
      if (is_transient(e.failure())) {
        transient_failure_ = e.what();
        continue;
      }
      failure_ = std::current_exception();
      done_.notify_all();
      return;
    } catch (...) {
      std::lock_guard lock(mutex_);
      failure_ = std::current_exception();
      done_.notify_all();
      return;
    }
    done_.notify_all();
  }
}

}  // namespace gravitas::daemon::store
