#include "daemon/gravitasd/cycle_sink_factory.hpp"

#include <unistd.h>

#include <filesystem>
#include <stdexcept>

#include "daemon/gravitasd/estimator_cycle_runner.hpp"
#include "daemon/service/log.hpp"
#include "daemon/service/synthetic_cycle_runner.hpp"
#include "daemon/store/history_store.hpp"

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

// The SQLite history (issue 4): one daemon run, then one transaction per cycle holding the
// cycle, its joint results, its trace and its per-joint verdicts.
class StoreCycleSink final : public service::CycleSink {
 public:
  explicit StoreCycleSink(const service::DaemonConfig& config)
      : store_(open(config.storage_path)), runner_(config.runner) {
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
  }

  ~StoreCycleSink() override {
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
    store_.in_transaction([&] {
      const store::CycleId id = store_.insert_cycle(record);
      for (const auto& joint : *cycle.health) {
        store::HealthVerdict verdict;
        verdict.device_id = joint.device_id();
        verdict.cycle = id;
        verdict.time_unix_s = unix_s(joint.stamp_ns());
        verdict.joint = joint.joint();
        verdict.severity = static_cast<store::Severity>(std::min<int>(joint.level(), 3));
        verdict.message = joint.message();
        verdict.evidence = {{"calibration_status", joint.calibration_status()}};
        for (const auto& h : joint.hypotheses()) {
          verdict.hypotheses.push_back({h.kind(), h.confidence()});
        }
        store_.insert_verdict(verdict);
      }
    });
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
