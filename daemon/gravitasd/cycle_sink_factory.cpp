#include "daemon/gravitasd/cycle_sink_factory.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "daemon/gravitasd/estimator_cycle_runner.hpp"
#include "daemon/service/duration.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/synthetic_cycle_runner.hpp"
#include "daemon/store/fault_tracker.hpp"
#include "daemon/store/history_store.hpp"
#include "daemon/store/rebaseline_marks.hpp"
#include "daemon/store/retention_worker.hpp"

namespace gravitas::daemon {

namespace {

double unix_s(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

double now_unix_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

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
                       {"method", device.method}});
  }
  return {{"source", config.source},        {"runner", config.runner},
          {"test_mode", config.test_mode},  {"interval_ms", config.interval.count()},
          {"cycles", config.cycles},        {"devices", devices},
          {"dds_domain", config.domain_id}, {"localhost_only", config.network.localhost_only}};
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
         service::format_duration(retention.interval);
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

store::Severity severity_of(const gravitas::msg::JointHealth& joint) {
  return static_cast<store::Severity>(std::min<int>(joint.level(), 3));
}

// The event a joint's verdict opens is named after the most likely explanation; without one it
// is a failed (or doubtful) self-test, or drift diagnostics could not isolate.
store::JointCondition condition_of(const gravitas::msg::JointHealth& joint,
                                   std::uint64_t daemon_cycle) {
  store::JointCondition condition;
  condition.joint = joint.joint();
  condition.severity = severity_of(joint);
  nlohmann::json hypotheses = nlohmann::json::array();
  for (const auto& h : joint.hypotheses()) {
    hypotheses.push_back({{"kind", h.kind()},
                          {"joint", h.joint()},
                          {"confidence", h.confidence()},
                          {"evidence", h.evidence()}});
  }
  if (!joint.hypotheses().empty()) {
    condition.kind = joint.hypotheses().front().kind();
    condition.confidence = std::clamp(joint.hypotheses().front().confidence(), 0.0, 1.0);
  } else {
    condition.kind = joint.message().rfind("parameter drift", 0) == 0 ? "drift" : "self_test";
  }
  condition.evidence = {{"message", joint.message()},
                        {"calibration_status", joint.calibration_status()},
                        {"daemon_cycle", daemon_cycle},
                        {"hypotheses", hypotheses}};
  return condition;
}

// The SQLite history (issue 4): one daemon run, then one transaction per cycle holding the
// cycle, its joint results, its trace, its per-joint verdicts and the fault events they open,
// escalate or clear. Retention runs beside it on its own connection and thread.
class StoreCycleSink final : public service::CycleSink {
 public:
  explicit StoreCycleSink(const service::DaemonConfig& config)
      : store_(open(config.storage_path)), runner_(config.runner), faults_(store_) {
    store::RunInfo run;
    run.started_unix_s = now_unix_s();
    run.software_version = GRAVITAS_VERSION;
    run.hostname = hostname();
    run.pid = ::getpid();
    run.config = config_json(config);
    run_ = store_.begin_run(run);
    service::log(service::Priority::kInfo,
                 "history: " + store_.path().string() + " (run " + std::to_string(run_) + ", " +
                     std::to_string(store_.cycle_count()) + " cycles stored before)");
    std::size_t open_events = 0;
    for (const auto& [key, events] : faults_.open()) {
      open_events += events.size();
    }
    if (open_events > 0) {
      service::log(service::Priority::kNotice,
                   "history: continuing " + std::to_string(open_events) + " open fault event(s)");
    }
    if (config.retention.interval.count() > 0) {
      store::RetentionPolicy policy;
      policy.trace_max_age_days = keep_days(config.retention.trace_max_age_days);
      policy.verdict_max_age_days = keep_days(config.retention.verdict_max_age_days);
      policy.cycle_max_age_days = keep_days(config.retention.cycle_max_age_days);
      retention_ = std::make_unique<store::RetentionWorker>(
          store_.path(), policy, config.retention.interval, store::StoreOptions{}, log_pass);
      service::log(service::Priority::kInfo, "retention: " + describe(config.retention));
    } else {
      service::log(service::Priority::kInfo, "retention: off (storage.retention_interval = 0)");
    }
  }

  ~StoreCycleSink() override {
    retention_.reset();  // stops after its current batch
    store_.end_run(run_, now_unix_s());
    store_.optimize();
  }
  StoreCycleSink(const StoreCycleSink&) = delete;
  StoreCycleSink& operator=(const StoreCycleSink&) = delete;

  void store(const service::CompletedCycle& cycle) override {
    store::CycleRecord record;
    record.device_id = cycle.device->id;
    record.started_unix_s = unix_s(cycle.started_ns);
    record.ended_unix_s = unix_s(cycle.finished_ns);
    record.run = run_;
    record.settings = {{"method", cycle.device->method},
                       {"runner", runner_},
                       {"seed", cycle.device->seed},
                       {"daemon_cycle", cycle.cycle}};
    record.result = *cycle.result;
    std::vector<store::JointCondition> conditions;
    for (const auto& joint : *cycle.health) {
      conditions.push_back(condition_of(joint, cycle.cycle));
    }
    // The events are written in the cycle's transaction; if it rolls back, so does the tracker.
    const store::FaultTracker before = faults_;
    store::FaultChanges changes;
    try {
      store_.in_transaction([&] {
        const store::CycleId id = store_.insert_cycle(record);
        for (const auto& joint : *cycle.health) {
          store::HealthVerdict verdict;
          verdict.device_id = joint.device_id();
          verdict.cycle = id;
          verdict.time_unix_s = unix_s(joint.stamp_ns());
          verdict.joint = joint.joint();
          verdict.severity = severity_of(joint);
          verdict.message = joint.message();
          verdict.evidence = {{"calibration_status", joint.calibration_status()}};
          for (const auto& h : joint.hypotheses()) {
            verdict.hypotheses.push_back({h.kind(), h.confidence()});
          }
          store_.insert_verdict(verdict);
        }
        changes =
            faults_.update(store_, cycle.device->id, id, unix_s(cycle.finished_ns), conditions);
      });
    } catch (...) {
      faults_ = before;
      throw;
    }
    if (changes.opened + changes.escalated + changes.cleared > 0) {
      service::log(service::Priority::kInfo,
                   cycle.device->id + " cycle " + std::to_string(cycle.cycle) +
                       ": fault events opened " + std::to_string(changes.opened) + ", escalated " +
                       std::to_string(changes.escalated) + ", cleared " +
                       std::to_string(changes.cleared));
    }
    if (retention_) {
      retention_->check();  // a failed retention pass is a store error: fatal
    }
  }

  std::vector<service::StoredResult> recent_results(const std::string& device_id, int joint_count,
                                                    std::size_t max_cycles) const override {
    store::HistoryFilter filter;
    filter.device_id = device_id;
    filter.limit = static_cast<std::int64_t>(max_cycles) * std::max(joint_count, 1);
    std::vector<service::StoredResult> results;
    std::optional<store::CycleId> current;
    store_.for_each_history_row(filter, [&](const store::HistoryRow& row) {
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
    for (const auto& mark : store::rebaseline_marks(store_, device_id)) {
      points.push_back({mark.device_id, mark.joint, mark.time_unix_s, mark.reason});
    }
    return points;
  }

  int rebaseline(const service::RebaselinePoint& point) override {
    const int closed = store::record_rebaseline(
        store_,
        store::RebaselineMark{point.device_id, point.joint, point.time_unix_s, point.reason});
    faults_.forget(point.device_id, point.joint);
    return closed;
  }

 private:
  static store::HistoryStore open(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::exists(parent)) {
      // As systemd's StateDirectory= would; outside systemd the default is /var/lib/gravitas.
      std::filesystem::create_directories(parent);
      service::log(service::Priority::kNotice, "history: created directory " + parent.string());
    }
    return store::HistoryStore::open_writer(path);
  }

  store::HistoryStore store_;
  std::string runner_;
  store::RunId run_ = 0;
  store::FaultTracker faults_;
  std::unique_ptr<store::RetentionWorker> retention_;
};

}  // namespace

std::unique_ptr<service::CycleSink> make_cycle_sink(const service::DaemonConfig& config) {
  return std::make_unique<StoreCycleSink>(config);
}

std::unique_ptr<service::CycleRunner> make_cycle_runner(const service::DaemonConfig& config,
                                                        const service::DeviceConfig& device) {
  if (config.runner == "synthetic") {
    return service::make_synthetic_runner(config, device);
  }
  return make_estimator_runner(config, device);
}

int device_joint_count(const service::DeviceConfig& device) {
  return service::synthetic_joint_count(device);
}

}  // namespace gravitas::daemon
