#pragma once
// gravitasd's main loop: schedules cycles of every supervised device on a worker thread, stores
// and publishes each completed cycle, answers DDS commands, keeps the systemd watchdog and the
// DDS liveliness fed, reloads on SIGHUP and stops within a second on SIGTERM/SIGINT.

#include <functional>
#include <memory>

#include "daemon/service/config.hpp"
#include "daemon/service/cycle_runner.hpp"
#include "daemon/service/cycle_sink.hpp"
#include "daemon/service/signals.hpp"

namespace gravitas::daemon::service {

struct ServiceHooks {
  RunnerFactory make_runner;
  JointCountFn joint_count;
  /// Opens the store named by the configuration.
  std::function<std::unique_ptr<CycleSink>(const DaemonConfig&)> make_sink;
  /// Re-reads the configuration (file + the same flags) for SIGHUP; throws on a bad file.
  std::function<DaemonConfig()> reload;
};

class Service {
 public:
  /// `config` must have passed validate().
  Service(DaemonConfig config, ServiceHooks hooks);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  /// Runs until stopped by a signal (returns 0) or, with config.cycles > 0, until every device
  /// has completed that many cycles (returns 0). Errors propagate as exceptions.
  int run(SignalFd& signals);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gravitas::daemon::service
