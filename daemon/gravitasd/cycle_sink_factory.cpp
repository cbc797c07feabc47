#include "daemon/gravitasd/cycle_sink_factory.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>

#include "daemon/program/program.hpp"
#include "daemon/service/log.hpp"
#include "daemon/store/calibration_versions.hpp"
#include "daemon/store/fault_tracker.hpp"
#include "daemon/store/history_writer.hpp"
#include "daemon/store/rebaseline_marks.hpp"
#include "daemon/store/retention_worker.hpp"
#include "daemon/store/retry_queue.hpp"
#include "daemon/time/duration.hpp"
#include "daemon/time/unix_time.hpp"
#include "diagnostics/health.hpp"
#include "estimator/joint_status.hpp"
#include "plant/fault.hpp"

namespace gravitas::daemon {

namespace {

using Clock = std::chrono::steady_clock;

using time::now_unix_s;
using time::unix_seconds;

std::string hostname() {
  char buffer[256] = {};
  ::gethostname(buffer, sizeof buffer - 1);
  return buffer;
}

nlohmann::json config_json(const service::DaemonConfig& config) {
  nlohmann::json devices = nlohmann::json::array();
  for (const auto& device : config.devices) {
    devices.push_back({{"id", device.id},
                       {"model", device.model},
                       {"seed", device.seed},
                       {"method", std::string(estimator::to_string(device.method))}});
  }
  return {{"source", config.source},
          {"runner", std::string(service::to_string(config.runner))},
          {"test_mode", config.test_mode},
          {"interval_ms", config.interval.count()},
          {"check_interval_ms", config.check_interval.count()},
          {"cycles", config.cycles},
          {"devices", devices},
          {"dds_domain", config.domain_id},
          {"localhost_only", config.network.localhost_only}};
}

std::optional<double> keep_days(double days) {
  return days > 0.0 ? std::optional<double>(days) : std::nullopt;
}

std::string describe(const service::RetentionConfig& retention) {
  const auto age = [](const std::optional<double>& days) {
    return days ? nlohmann::json(*days).dump() + " d" : std::string("kept");
  };
  return "traces " + age(keep_days(retention.trace_max_age_days)) + ", verdicts " +
         age(keep_days(retention.verdict_max_age_days)) + ", cycles " +
         age(keep_days(retention.cycle_max_age_days)) + ", a pass every " +
         time::format_duration(retention.interval);
}

void log_pass(const store::RetentionReport& report) {
  if (report.traces_dropped + report.cycles_deleted + report.verdicts_deleted == 0) {
    return;
  }
  service::log(service::Priority::kInfo,
               "retention: dropped " + std::to_string(report.traces_dropped) + " trace(s) (" +
                   std::to_string(report.trace_points_deleted) + " points), deleted " +
                   std::to_string(report.cycles_deleted) + " cycle(s) and " +
                   std::to_string(report.verdicts_deleted) + " verdict(s)");
}

// The event a joint's verdict opens is named after the most likely explanation; without one it
// is drift diagnostics could not isolate, or a failed (or doubtful) self-test.
store::JointCondition condition_of(const diagnostics::JointHealth& joint,
                                   std::string_view calibration_status,
                                   std::uint64_t daemon_cycle) {
  store::JointCondition condition;
  condition.joint = joint.joint;
  condition.severity = joint.level;
  nlohmann::json hypotheses = nlohmann::json::array();
  for (const auto& h : joint.hypotheses) {
    hypotheses.push_back({{"kind", std::string(plant::to_string(h.kind))},
                          {"joint", h.joint},
                          {"confidence", h.confidence},
                          {"evidence", diagnostics::describe(h.evidence)}});
  }
  if (!joint.hypotheses.empty()) {
    condition.kind = std::string(plant::to_string(joint.hypotheses.front().kind));
    condition.confidence = std::clamp(joint.hypotheses.front().confidence, 0.0, 1.0);
  } else {
    condition.kind = joint.basis == diagnostics::Basis::kDrift ? "drift" : "self_test";
  }
  condition.evidence = {{"message", joint.message},
                        {"calibration_status", calibration_status},
                        {"daemon_cycle", daemon_cycle},
                        {"hypotheses", hypotheses}};
  return condition;
}

// The joint's calibration status in the cycle's result ("error" for a joint it lacks).
std::string_view calibration_status_of(const estimator::CalibrationResult& result, int joint) {
  for (const auto& r : result.joints) {
    if (r.joint == joint) return estimator::joint_status_name(r.status);
  }
  return "error";
}

service::StoreState state_of(store::StoreFailure failure) {
  switch (failure) {
    case store::StoreFailure::kFull:
      return service::StoreState::kFull;
    case store::StoreFailure::kIo:
      return service::StoreState::kIoError;
    case store::StoreFailure::kBusy:
      return service::StoreState::kBusy;
    case store::StoreFailure::kOther:
      break;
  }
  return service::StoreState::kFailing;
}

std::string what_to_do(store::StoreFailure failure, const std::string& path) {
  switch (failure) {
    case store::StoreFailure::kFull:
      return "free space on the file system of " + path +
             " (or set a shorter storage retention, or move storage.path and restart)";
    case store::StoreFailure::kIo:
      return "check the disk holding " + path + " (kernel log, SMART), its quota and size limits";
    case store::StoreFailure::kBusy:
      return "another process holds a write lock on " + path + " for long; stop it";
    case store::StoreFailure::kOther:
      break;
  }
  return "see the error above; move " + path + " aside and restore a backup if it is damaged";
}

// A completed cycle as the store writes it, owned, so it can wait in the queue.
struct PendingCycle {
  store::CycleRecord record;
  std::vector<store::HealthVerdict> verdicts;  ///< their cycle is set when written
  std::vector<store::JointCondition> conditions;
  std::string device_id;
  std::uint64_t daemon_cycle = 0;
  double finished_unix_s = 0.0;
};

// The SQLite history: one daemon run, then one transaction per cycle holding the cycle, its
// joint results, its trace, its per-joint verdicts and the fault events they open, escalate or
// clear. Retention runs beside it on its own connection and thread. While the store fails
// (full disk, I/O error; or it could not be opened at start) cycles wait in a bounded queue
// and are retried with backoff; the episode is logged once at error and its end at notice.
class StoreCycleSink final : public service::CycleSink {
 public:
  explicit StoreCycleSink(const service::DaemonConfig& config)
      : path_(config.storage_path),
        runner_(service::to_string(config.runner)),
        config_json_(config_json(config)),
        retention_config_(config.retention) {
    try {
      queue_.attempt(Clock::now(), [&] { open_store(); });
    } catch (const store::StoreError& e) {
      if (!store::is_transient(e.failure())) {
        throw;  // a foreign, newer, corrupt or unreadable file: gravitasd exits saying so
      }
      log_trouble();
    }
  }

  ~StoreCycleSink() override {
    retention_.reset();  // stops after its current batch
    try {
      flush(Clock::time_point::max());  // a last attempt for the cycles still waiting
      if (!queue_.empty()) {
        service::log(service::Priority::kError,
                     "history: stopping with " + std::to_string(queue_.size()) +
                         " completed cycle(s) not stored: " + queue_.trouble()->message);
      }
      if (store_) {
        store_->end_run(run_, now_unix_s());
        store_->optimize();
      }
    } catch (const std::exception& e) {
      // A destructor must not throw; the run simply stays without an end time.
      service::log(service::Priority::kError, std::string("history: at stop: ") + e.what());
    }
  }
  StoreCycleSink(const StoreCycleSink&) = delete;
  StoreCycleSink& operator=(const StoreCycleSink&) = delete;

  bool store(const service::CompletedCycle& cycle) override {
    if (queue_.push(pending(cycle)) && !drop_logged_) {
      drop_logged_ = true;
      service::log(service::Priority::kWarning,
                   "history: " + std::to_string(queue_.policy().capacity) +
                       " cycles wait already; dropping the oldest waiting cycle (drops are "
                       "counted and reported when storing works again)");
    }
    flush(Clock::now());
    return queue_.empty() && !queue_.trouble();
  }

  void retry() override { flush(Clock::now()); }

  [[nodiscard]] std::optional<Clock::time_point> next_retry() const override {
    return queue_.next_attempt();
  }

  [[nodiscard]] service::StoreStatus status() const override {
    service::StoreStatus status;
    status.queued = queue_.size();
    status.dropped = queue_.dropped_total();
    if (const auto& trouble = queue_.trouble()) {
      status.state = state_of(trouble->failure);
      status.message = trouble->message + "; " + what_to_do(trouble->failure, path_);
    }
    return status;
  }

  std::vector<service::StoredResult> recent_results(const std::string& device_id, int joint_count,
                                                    std::size_t max_cycles) const override {
    std::vector<service::StoredResult> results;
    if (!store_) {
      return results;  // not open (yet): diagnostics start from this run's cycles
    }
    store::HistoryFilter filter;
    filter.device_id = device_id;
    filter.limit = static_cast<std::int64_t>(max_cycles) * std::max(joint_count, 1);
    std::optional<store::CycleId> current;
    store_->for_each_history_row(filter, [&](const store::HistoryRow& row) {
      if (!current || *current != row.cycle) {
        current = row.cycle;
        results.emplace_back();
        results.back().started_unix_s = row.started_unix_s;
        results.back().result.device = row.model;
        results.back().result.method = row.method;
        results.back().result.status = row.cycle_status;
      }
      results.back().result.joints.push_back(row.result);
    });
    return results;
  }

  std::vector<service::RebaselinePoint> rebaseline_marks(
      const std::string& device_id) const override {
    std::vector<service::RebaselinePoint> points;
    if (!store_) {
      return points;
    }
    for (const auto& mark : store::rebaseline_marks(*store_, device_id)) {
      points.push_back({mark.device_id, mark.joint, mark.time_unix_s, mark.reason});
    }
    return points;
  }

  int rebaseline(const service::RebaselinePoint& point) override {
    // A mark written before the waiting cycles would close events they are yet to open.
    require_working("the re-baseline cannot be recorded");
    int closed = 0;
    write([&] {
      closed = store::record_rebaseline(
          *store_,
          store::RebaselineMark{point.device_id, point.joint, point.time_unix_s, point.reason});
    });
    faults_->forget(point.device_id, point.joint);
    return closed;
  }

  std::optional<calibration::Active> active_calibration(
      const std::string& device_id) const override {
    require_working("the calibration version in effect cannot be read");
    return store::active_calibration(*store_, device_id);
  }

  std::uint64_t last_calibration_version(const std::string& device_id) const override {
    require_working("calibration versions cannot be numbered");
    return store::last_version(*store_, device_id);
  }

  std::optional<calibration::Version> calibration_version(const std::string& device_id,
                                                          std::uint64_t version,
                                                          std::uint64_t before) const override {
    require_working("calibration versions cannot be read");
    return store::calibration_version(*store_, device_id, version, before);
  }

  void record_version(const calibration::Version& version,
                      const calibration::Handover& handover) override {
    require_working("the calibration version cannot be recorded");
    write([&] { store::record_version(*store_, version, handover); });
  }

  void record_handover(const calibration::Handover& handover) override {
    require_working("the hand-over cannot be recorded");
    write([&] { store::record_handover(*store_, handover); });
  }

 private:
  std::string status_name() const { return std::string(service::store_state_name(status().state)); }

  // Re-baseline marks and calibration versions are written only while nothing waits: a mark
  // before waiting cycles would close events they are yet to open, and a version number handed
  // to a device must be the store's.
  void require_working(const std::string& what) const {
    if (!store_ || queue_.trouble() || !queue_.empty()) {
      throw std::runtime_error("the history store is failing (" + status_name() + "), so " + what +
                               "; retry when storing works again");
    }
  }

  // One write outside the cycle queue; a StoreError is logged as the store's trouble and rethrown.
  template <class Body>
  void write(Body&& body) {
    try {
      queue_.attempt(Clock::now(), std::forward<Body>(body));
    } catch (const store::StoreError&) {
      log_trouble();
      throw;
    }
  }

  static store::HistoryWriter open(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::exists(parent)) {
      // As systemd's StateDirectory= would; outside systemd the default is /var/lib/gravitas.
      std::filesystem::create_directories(parent);
      service::log(service::Priority::kNotice, "history: created directory " + parent.string());
    }
    return store::HistoryWriter::open_writer(path);
  }

  // Opens, migrates, records the run and starts retention; the sink is open only when all of
  // it succeeded.
  void open_store() {
    auto db = open(path_);
    store::RunInfo run;
    run.started_unix_s = now_unix_s();
    run.software_version = std::string(program::project_version());
    run.hostname = hostname();
    run.pid = ::getpid();
    run.config = config_json_;
    const store::RunId run_id = db.begin_run(run);
    store::FaultTracker faults(db);
    std::unique_ptr<store::RetentionWorker> retention;
    if (retention_config_.interval.count() > 0) {
      store::RetentionPolicy policy;
      policy.trace_max_age_days = keep_days(retention_config_.trace_max_age_days);
      policy.verdict_max_age_days = keep_days(retention_config_.verdict_max_age_days);
      policy.cycle_max_age_days = keep_days(retention_config_.cycle_max_age_days);
      retention = std::make_unique<store::RetentionWorker>(
          db.path(), policy, retention_config_.interval, store::StoreOptions{}, log_pass);
    }
    service::log(service::Priority::kInfo,
                 "history: " + db.path().string() + " (run " + std::to_string(run_id) + ", " +
                     std::to_string(db.cycle_count()) + " cycles stored before)");
    std::size_t open_events = 0;
    for (const auto& [key, events] : faults.open()) {
      open_events += events.size();
    }
    if (open_events > 0) {
      service::log(service::Priority::kNotice,
                   "history: continuing " + std::to_string(open_events) + " open fault event(s)");
    }
    service::log(service::Priority::kInfo,
                 retention ? "retention: " + describe(retention_config_)
                           : std::string("retention: off (storage.retention_interval = 0)"));
    store_.emplace(std::move(db));
    run_ = run_id;
    faults_.emplace(std::move(faults));
    retention_ = std::move(retention);
  }

  // cycles.pace_json: what `gravitas show` prints of a paced cycle (docs/REALTIME.md).
  static nlohmann::json pace_json(const pace::PacedRun& run) {
    const pace::PaceFigures& f = run.figures;
    return {{"periods", f.periods},
            {"writes", f.writes},
            {"misses", f.misses},
            {"braked_misses", f.braked_misses},
            {"miss_fraction", f.miss_fraction()},
            {"jitter_p50_s", f.jitter_p50_s},
            {"jitter_p99_s", f.jitter_p99_s},
            {"jitter_max_s", f.jitter_max_s},
            {"worst_read_to_write_s", f.worst_latency_s},
            {"elapsed_s", f.elapsed_s},
            {"period_s", f.period_s},
            {"tolerance_s", f.tolerance_s},
            {"sched_fifo", run.grant.fifo},
            {"priority", run.grant.priority},
            {"memory_locked", run.grant.memory_locked}};
  }

  PendingCycle pending(const service::CompletedCycle& cycle) const {
    PendingCycle p;
    p.device_id = cycle.device->id;
    p.daemon_cycle = cycle.cycle;
    p.finished_unix_s = unix_seconds(cycle.finished_ns);
    p.record.device_id = cycle.device->id;
    p.record.started_unix_s = unix_seconds(cycle.started_ns);
    p.record.ended_unix_s = p.finished_unix_s;
    p.record.settings = {{"method", std::string(estimator::to_string(cycle.device->method))},
                         {"runner", runner_},
                         {"seed", cycle.device->seed},
                         {"daemon_cycle", cycle.cycle}};
    if (cycle.pace != nullptr) {
      p.record.pace = pace_json(*cycle.pace);
    }
    if (cycle.check != nullptr) {
      return pending_check(cycle, std::move(p));
    }
    p.record.result = *cycle.result;
    if (cycle.result->interrupted) {
      // Recorded with what was published; it neither opens nor clears fault events.
      for (const auto& joint : cycle.health->joints) {
        p.verdicts.push_back(verdict_of(
            cycle, joint, p.finished_unix_s,
            {{"interruption", std::string(estimator::to_string(cycle.result->interruption))}}));
      }
      return p;
    }
    for (const auto& joint : cycle.health->joints) {
      const std::string_view status = calibration_status_of(*cycle.result, joint.joint);
      p.conditions.push_back(condition_of(joint, status, cycle.cycle));
      p.verdicts.push_back(
          verdict_of(cycle, joint, p.finished_unix_s, {{"calibration_status", status}}));
    }
    return p;
  }

  static store::HealthVerdict verdict_of(const service::CompletedCycle& cycle,
                                         const diagnostics::JointHealth& joint, double time_unix_s,
                                         nlohmann::json evidence) {
    store::HealthVerdict verdict;
    verdict.device_id = cycle.device->id;
    verdict.time_unix_s = time_unix_s;
    verdict.joint = joint.joint;
    verdict.severity = joint.level;
    verdict.message = joint.message;
    verdict.evidence = std::move(evidence);
    for (const auto& h : joint.hypotheses) {
      verdict.hypotheses.push_back({std::string(plant::to_string(h.kind)), h.confidence});
    }
    return verdict;
  }

  // A quick check: its row and per-joint outcome, and the verdicts after it. It neither opens
  // nor clears fault events: those follow the full calibrations, which diagnostics assess.
  static PendingCycle pending_check(const service::CompletedCycle& cycle, PendingCycle p) {
    const estimator::CheckResult& check = *cycle.check;
    p.record.check = check;
    p.record.result.device = check.device.empty() ? cycle.device->model : check.device;
    p.record.result.seed = check.seed;
    p.record.result.method = std::string(estimator::to_string(cycle.device->method));
    p.record.result.status = check.status;
    p.record.result.sim_time_s = check.sim_time_s;
    p.record.result.wall_time_s = check.wall_time_s;
    for (const auto& joint : cycle.health->joints) {
      const auto it = std::find_if(check.joints.begin(), check.joints.end(),
                                   [&](const auto& c) { return c.joint == joint.joint; });
      p.verdicts.push_back(verdict_of(
          cycle, joint, p.finished_unix_s,
          {{"check_cause",
            it == check.joints.end() ? "none" : std::string(estimator::to_string(it->cause))}}));
    }
    return p;
  }

  // One cycle in one transaction. The events are written in it; if it rolls back, so does the
  // tracker.
  void write(PendingCycle& p) {
    p.record.run = run_;
    const store::FaultTracker before = *faults_;
    store::FaultChanges changes;
    try {
      store_->in_transaction([&] {
        const store::CycleId id = store_->insert_cycle(p.record);
        for (auto& verdict : p.verdicts) {
          verdict.cycle = id;
          store_->insert_verdict(verdict);
        }
        if (!p.record.check) {
          changes = faults_->update(*store_, p.device_id, id, p.finished_unix_s, p.conditions);
        }
      });
    } catch (...) {
      *faults_ = before;
      throw;
    }
    if (changes.opened + changes.escalated + changes.cleared > 0) {
      service::log(service::Priority::kInfo,
                   p.device_id + " cycle " + std::to_string(p.daemon_cycle) +
                       ": fault events opened " + std::to_string(changes.opened) + ", escalated " +
                       std::to_string(changes.escalated) + ", cleared " +
                       std::to_string(changes.cleared));
    }
  }

  // Opens the store if it is not, then writes the waiting cycles, when the backoff allows.
  void flush(Clock::time_point now) {
    if (!queue_.due(now)) {
      return;
    }
    store::DrainReport report;
    try {
      if (!store_) {
        queue_.attempt(now, [&] { open_store(); });
      }
      report = queue_.drain(now, [&](PendingCycle& p) { write(p); });
    } catch (const store::StoreError&) {
      // Opening failed again; the queue has noted it.
    }
    if (queue_.trouble()) {
      log_trouble();
    }
    if (report.ended) {
      service::log(service::Priority::kNotice,
                   "history: storing again after " + std::to_string(report.ended_trouble.attempts) +
                       " failed attempt(s); " + std::to_string(report.written) +
                       " waiting cycle(s) stored, " + std::to_string(report.ended_trouble.dropped) +
                       " dropped while the store failed (queue full)");
      trouble_logged_ = false;
      drop_logged_ = false;
    }
    if (retention_) {
      retention_->check();  // a retention pass that failed for good is a store error: fatal
      if (const auto failed = retention_->take_transient_failure()) {
        service::log(
            service::Priority::kWarning,
            "retention: a pass failed and is tried again at the next interval: " + *failed);
      }
    }
  }

  // The episode's first failure, once, with what gravitasd does and what the operator can do.
  void log_trouble() {
    if (trouble_logged_ || !queue_.trouble()) {
      return;
    }
    trouble_logged_ = true;
    const auto& trouble = *queue_.trouble();
    const auto& policy = queue_.policy();
    service::log(service::Priority::kError,
                 "history: cannot store cycles (store_state " +
                     std::string(service::store_state_name(state_of(trouble.failure))) +
                     "): " + trouble.message + ". To fix: " + what_to_do(trouble.failure, path_) +
                     ". gravitasd keeps running: completed cycles wait in memory (at most " +
                     std::to_string(policy.capacity) +
                     "; beyond that the oldest is dropped and counted), storing is retried after " +
                     time::format_duration(policy.first_delay) + " doubling up to " +
                     time::format_duration(policy.max_delay) + ", and it resumes by itself");
  }

  std::string path_;
  std::string runner_;
  nlohmann::json config_json_;
  service::RetentionConfig retention_config_;
  store::RetryQueue<PendingCycle> queue_;
  bool trouble_logged_ = false;
  bool drop_logged_ = false;
  std::optional<store::HistoryWriter> store_;
  store::RunId run_ = 0;
  std::optional<store::FaultTracker> faults_;
  std::unique_ptr<store::RetentionWorker> retention_;
};

}  // namespace

std::unique_ptr<service::CycleSink> make_cycle_sink(const service::DaemonConfig& config) {
  return std::make_unique<StoreCycleSink>(config);
}

}  // namespace gravitas::daemon
